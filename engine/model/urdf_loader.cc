#include "engine/model/urdf_loader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/model/package_path.h"
#include "engine/model/xml_check.h"

namespace tb {
namespace {

// urdfdom reports problems through console_bridge (printed to stderr by
// default). While parsing we route them here instead, so the user sees one
// message from us. urdfdom logs some errors (a bad number in a <box size>, a
// bad <mass value>) and still returns a model without the broken element, so
// any logged error counts as a failure. console_bridge's handler is global,
// hence the mutex.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

std::mutex& ConsoleMutex() {
  static std::mutex m;
  return m;
}

std::string Line(const TiXmlNode* node) { return "line " + std::to_string(node->Row()); }

std::string Quoted(const char* s) { return std::string("'") + (s ? s : "") + "'"; }

// The parts of the document urdfdom does not report well (or at all) are
// checked here first, so messages name the element and its line.
class Prevalidator {
 public:
  explicit Prevalidator(const std::string& file) : file_(file) {}

  // Returns joint names in document order (used to order children stably).
  std::vector<std::string> run(const std::string& xml) {
    CheckXmlUtf8(file_, xml);
    CheckXmlDepth(file_, xml, 64, "a URDF");  // a URDF is at most a few levels deep
    TiXmlDocument doc;
    doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
    if (doc.Error()) {
      ThrowUserError(file_,
                     "line " + std::to_string(doc.ErrorRow()) + ", column " +
                         std::to_string(doc.ErrorCol()),
                     std::string("XML error: ") + doc.ErrorDesc() + "; fix the XML syntax");
    }
    const TiXmlElement* robot = doc.RootElement();
    if (robot == nullptr || std::string(robot->Value()) != "robot")
      ThrowUserError(file_, "", "the root element must be <robot name=\"...\">");
    if (robot->Attribute("name") == nullptr)
      ThrowUserError(file_, "<robot> (" + Line(robot) + ")", "missing attribute 'name'");

    std::set<std::string> links;
    for (const TiXmlElement* e = robot->FirstChildElement("link"); e;
         e = e->NextSiblingElement("link")) {
      const char* name = e->Attribute("name");
      if (name == nullptr)
        ThrowUserError(file_, "<link> (" + Line(e) + ")", "missing attribute 'name'");
      const std::string place = "link " + Quoted(name) + " (" + Line(e) + ")";
      if (!links.insert(name).second) ThrowUserError(file_, place, "link defined twice");
      checkLink(e, place);
    }
    if (links.empty()) ThrowUserError(file_, "<robot>", "no <link> elements");

    std::vector<std::string> joints;
    std::set<std::string> children;
    for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
         e = e->NextSiblingElement("joint")) {
      const char* name = e->Attribute("name");
      if (name == nullptr)
        ThrowUserError(file_, "<joint> (" + Line(e) + ")", "missing attribute 'name'");
      const std::string place = "joint " + Quoted(name) + " (" + Line(e) + ")";
      for (const std::string& j : joints)
        if (j == name) ThrowUserError(file_, place, "joint defined twice");
      joints.push_back(name);
      checkJoint(e, place, links, children);
    }
    checkTree();
    return joints;
  }

 private:
  void requireAttrs(const TiXmlElement* e, const std::string& place,
                    std::initializer_list<const char*> attrs) {
    for (const char* a : attrs) {
      if (e->Attribute(a) == nullptr)
        ThrowUserError(file_, place,
                       "<" + std::string(e->Value()) + "> (" + Line(e) +
                           ") is missing attribute '" + a + "'");
    }
  }

  void checkLink(const TiXmlElement* link, const std::string& place) {
    if (const TiXmlElement* in = link->FirstChildElement("inertial")) {
      const TiXmlElement* mass = in->FirstChildElement("mass");
      if (mass == nullptr)
        ThrowUserError(file_, place, "<inertial> (" + Line(in) + ") needs a <mass value=\"kg\"/>");
      requireAttrs(mass, place, {"value"});
      const TiXmlElement* inertia = in->FirstChildElement("inertia");
      if (inertia == nullptr)
        ThrowUserError(file_, place,
                       "<inertial> (" + Line(in) +
                           ") needs an <inertia ixx ixy ixz iyy iyz izz/> element");
      requireAttrs(inertia, place, {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"});
    }
    for (const char* kind : {"visual", "collision"}) {
      for (const TiXmlElement* v = link->FirstChildElement(kind); v;
           v = v->NextSiblingElement(kind)) {
        const TiXmlElement* g = v->FirstChildElement("geometry");
        if (g == nullptr || g->FirstChildElement() == nullptr)
          ThrowUserError(file_, place,
                         "<" + std::string(kind) + "> (" + Line(v) +
                             ") needs a <geometry> with a box, cylinder, sphere or mesh");
        const TiXmlElement* s = g->FirstChildElement();
        const std::string type = s->Value();
        if (type == "box") {
          requireAttrs(s, place, {"size"});
        } else if (type == "cylinder") {
          requireAttrs(s, place, {"radius", "length"});
        } else if (type == "sphere") {
          requireAttrs(s, place, {"radius"});
        } else if (type == "mesh") {
          requireAttrs(s, place, {"filename"});
        } else {
          ThrowUserError(file_, place,
                         "<" + type + "> (" + Line(s) +
                             ") is not a URDF geometry; use box, cylinder, sphere or mesh");
        }
      }
    }
  }

  void checkJoint(const TiXmlElement* joint, const std::string& place,
                  const std::set<std::string>& links, std::set<std::string>& children) {
    const char* type_attr = joint->Attribute("type");
    if (type_attr == nullptr) ThrowUserError(file_, place, "missing attribute 'type'");
    const std::string type = type_attr;
    if (type == "floating" || type == "planar")
      ThrowUserError(file_, place,
                     "unsupported joint type '" + type +
                         "' (teachbench supports revolute, continuous, prismatic and fixed)");
    if (type != "revolute" && type != "continuous" && type != "prismatic" && type != "fixed")
      ThrowUserError(file_, place,
                     "unknown joint type '" + type +
                         "' (use revolute, continuous, prismatic or fixed)");
    for (const char* role : {"parent", "child"}) {
      const TiXmlElement* r = joint->FirstChildElement(role);
      if (r == nullptr || r->Attribute("link") == nullptr)
        ThrowUserError(file_, place, std::string("needs a <") + role + " link=\"...\"/> element");
      const std::string link = r->Attribute("link");
      if (links.count(link) == 0)
        ThrowUserError(file_, place,
                       std::string(role) + " link '" + link + "' is not defined by any <link>");
      if (std::string(role) == "child" && !children.insert(link).second)
        ThrowUserError(file_, place,
                       "link '" + link + "' is already the child of another joint");
    }
    parent_of_[joint->FirstChildElement("child")->Attribute("link")] = {
        joint->FirstChildElement("parent")->Attribute("link"), place};
    if (type == "revolute" || type == "prismatic") {
      const TiXmlElement* limit = joint->FirstChildElement("limit");
      if (limit == nullptr)
        ThrowUserError(file_, place,
                       "a " + type +
                           " joint needs <limit lower=\"..\" upper=\"..\" effort=\"..\" "
                           "velocity=\"..\"/>");
      requireAttrs(limit, place, {"effort", "velocity"});
    }
  }

  // The joints must make a tree: a link that is its own ancestor (a kinematic
  // loop) is refused here (urdfdom would fail on it, and leak the loop's links).
  void checkTree() const {
    for (const auto& [start, unused] : parent_of_) {
      std::string link = start;
      for (size_t steps = 0; steps <= parent_of_.size(); ++steps) {
        const auto up = parent_of_.find(link);
        if (up == parent_of_.end()) break;
        link = up->second.first;
        if (link == start)
          ThrowUserError(file_, up->second.second,
                         "link '" + start + "' is its own ancestor (a kinematic loop); the joints must form a tree");
      }
    }
  }

  std::string file_;
  std::map<std::string, std::pair<std::string, std::string>> parent_of_;  // child link -> parent link, joint place
};

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool ConvertGeometry(const urdf::GeometrySharedPtr& g, Geometry& out, std::string* mesh_uri) {
  if (!g) return false;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto* b = static_cast<const urdf::Box*>(g.get());
      out.type = GeometryType::kBox;
      out.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto* c = static_cast<const urdf::Cylinder*>(g.get());
      out.type = GeometryType::kCylinder;
      out.size = Eigen::Vector3d(c->radius, c->length, 0.0);
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto* s = static_cast<const urdf::Sphere*>(g.get());
      out.type = GeometryType::kSphere;
      out.size = Eigen::Vector3d(s->radius, 0.0, 0.0);
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto* m = static_cast<const urdf::Mesh*>(g.get());
      out.type = GeometryType::kMesh;
      out.mesh_scale = Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
      *mesh_uri = m->filename;
      return true;
    }
  }
  return false;
}

class Builder {
 public:
  Builder(const std::string& file, const urdf::ModelInterface& urdf,
          const std::vector<std::string>& joint_order)
      : file_(file), urdf_(urdf), joint_order_(joint_order) {}

  RobotModel build() {
    RobotModel model;
    model.name = urdf_.getName();
    model.source_path = file_;
    urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) ThrowUserError(file_, "<robot>", "no root link");

    // children of each link, in the document order of their joints
    std::map<std::string, std::vector<std::string>> child_joints;
    for (const std::string& jn : joint_order_) {
      urdf::JointConstSharedPtr j = urdf_.getJoint(jn);
      if (j) child_joints[j->parent_link_name].push_back(jn);
    }

    // depth-first from the root so every link follows its parent and a chain
    // stays contiguous (left arm, then right arm)
    std::vector<std::pair<std::string, std::string>> stack;  // (link, joint that reaches it)
    stack.emplace_back(root->name, "");
    while (!stack.empty()) {
      auto [link_name, joint_name] = stack.back();
      stack.pop_back();
      const int link_index = static_cast<int>(model.links.size());
      model.links.push_back(convertLink(*urdf_.getLink(link_name)));
      if (!joint_name.empty()) {
        Joint joint = convertJoint(*urdf_.getJoint(joint_name));
        joint.parent_link = model.linkIndex(urdf_.getJoint(joint_name)->parent_link_name);
        joint.child_link = link_index;
        if (joint.type != JointType::kFixed) {
          joint.dof = model.numDofs();
          model.dof_joints.push_back(static_cast<int>(model.joints.size()));
        }
        model.links[link_index].parent_joint = static_cast<int>(model.joints.size());
        model.joints.push_back(joint);
      }
      const auto it = child_joints.find(link_name);
      if (it == child_joints.end()) continue;
      for (auto c = it->second.rbegin(); c != it->second.rend(); ++c)
        stack.emplace_back(urdf_.getJoint(*c)->child_link_name, *c);
    }
    return model;
  }

 private:
  Link convertLink(const urdf::Link& in) {
    Link link;
    link.name = in.name;
    const std::string place = "link '" + in.name + "'";
    if (in.inertial) {
      const urdf::Inertial& i = *in.inertial;
      if (!(i.mass >= 0.0) || !(i.mass <= 1e6))
        ThrowUserError(file_, place, "<inertial>: mass must be in [0, 1e6] kg, got " + std::to_string(i.mass));
      Eigen::Matrix3d inertia;
      inertia << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      CheckInertia(inertia, i.mass, place);
      const Eigen::Isometry3d origin = ToIsometry(i.origin);
      link.inertial.mass = i.mass;
      link.inertial.com = origin.translation();
      // URDF gives the tensor in the inertial frame; we keep link-frame axes
      link.inertial.inertia = origin.linear() * inertia * origin.linear().transpose();
    }
    int n = 0;
    for (const urdf::VisualSharedPtr& v : in.visual_array) {
      if (!v) continue;
      Geometry g = convertGeometry(v->geometry, place + ": visual " + std::to_string(n++));
      g.origin = ToIsometry(v->origin);
      urdf::MaterialConstSharedPtr mat = v->material;
      if (!mat && !v->material_name.empty()) mat = urdf_.getMaterial(v->material_name);
      if (mat) {
        const urdf::Color& c = mat->color;
        const bool texture_only = !mat->texture_filename.empty() && c.r == 0.0f &&
                                  c.g == 0.0f && c.b == 0.0f;
        if (!texture_only) g.rgba = Eigen::Vector4f(c.r, c.g, c.b, c.a);
      }
      link.visuals.push_back(g);
    }
    n = 0;
    for (const urdf::CollisionSharedPtr& c : in.collision_array) {
      if (!c) continue;
      Geometry g = convertGeometry(c->geometry, place + ": collision " + std::to_string(n++));
      g.origin = ToIsometry(c->origin);
      link.collisions.push_back(g);
    }
    return link;
  }

  Geometry convertGeometry(const urdf::GeometrySharedPtr& in, const std::string& place) {
    Geometry g;
    std::string uri;
    if (!ConvertGeometry(in, g, &uri)) ThrowUserError(file_, place, "missing or unknown geometry");
    if (g.type == GeometryType::kMesh) {
      if (!g.mesh_scale.allFinite() || (g.mesh_scale.array() == 0.0).any() || (g.mesh_scale.array().abs() > 1e3).any())
        ThrowUserError(file_, place, "mesh '" + uri + "': scale must be finite, non-zero and at most 1000 per axis");
      const ResolvedResource r = ResolveResourceUri(uri, file_);
      if (!r.ok) ThrowUserError(file_, place, "mesh '" + uri + "': " + r.error);
      std::error_code ec;
      if (!std::filesystem::is_regular_file(r.path, ec))
        ThrowUserError(file_, place,
                       "mesh file not found: '" + uri + "' (resolved to " + r.path + ")");
      g.mesh_path = r.path;
    } else if (!g.size.allFinite() || (g.size.array() < 0.0).any()) {
      ThrowUserError(file_, place, "geometry sizes must be finite and >= 0 m");
    }
    return g;
  }

  // A physical inertia tensor: finite, symmetric positive definite, its
  // principal moments obeying the triangle inequality (each at most the sum
  // of the other two); zero only for a massless link. ODE aborts on others.
  void CheckInertia(const Eigen::Matrix3d& inertia, double mass, const std::string& place) const {
    if (!inertia.allFinite() || inertia.cwiseAbs().maxCoeff() > 1e6)
      ThrowUserError(file_, place, "<inertia>: values must be finite and at most 1e6 kg m^2");
    if (mass == 0.0) {
      if (inertia.cwiseAbs().maxCoeff() != 0.0)
        ThrowUserError(file_, place, "<inertia>: a massless link (mass 0) must have a zero inertia");
      return;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
    const Eigen::Vector3d m = eig.eigenvalues();  // ascending
    if (!(m[0] > 0.0))
      ThrowUserError(file_, place,
                     "<inertia>: not positive definite (principal moments " + std::to_string(m[0]) + ", " +
                         std::to_string(m[1]) + ", " + std::to_string(m[2]) + " kg m^2); every moment must be > 0");
    if (m[2] > (m[0] + m[1]) * (1.0 + 1e-9))
      ThrowUserError(file_, place,
                     "<inertia>: principal moments " + std::to_string(m[0]) + ", " + std::to_string(m[1]) + ", " +
                         std::to_string(m[2]) + " kg m^2 break the triangle inequality (the largest must be at most "
                         "the sum of the other two); no rigid body has such a tensor");
  }

  Joint convertJoint(const urdf::Joint& in) {
    Joint j;
    j.name = in.name;
    const std::string place = "joint '" + in.name + "'";
    j.origin = ToIsometry(in.parent_to_joint_origin_transform);
    const double inf = std::numeric_limits<double>::infinity();
    switch (in.type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
      default: ThrowUserError(file_, place, "unsupported joint type");
    }
    if (j.type != JointType::kFixed) {
      const Eigen::Vector3d axis(in.axis.x, in.axis.y, in.axis.z);
      if (!(axis.norm() > 1e-12)) ThrowUserError(file_, place, "<axis xyz> must not be zero");
      j.axis = axis.normalized();
    }
    if (in.limits) {
      j.lower = in.limits->lower;
      j.upper = in.limits->upper;
      j.effort = in.limits->effort;
      j.velocity = in.limits->velocity;
    }
    if (j.type == JointType::kContinuous) {
      j.lower = -inf;
      j.upper = inf;
    } else if (j.type == JointType::kFixed) {
      j.lower = j.upper = 0.0;
    } else if (!(j.lower <= j.upper)) {
      ThrowUserError(file_, place, "<limit>: lower must be <= upper");
    }
    if (j.effort < 0.0 || j.velocity < 0.0)
      ThrowUserError(file_, place, "<limit>: effort and velocity must be >= 0");
    if (in.dynamics) j.damping = in.dynamics->damping;
    return j;
  }

  const std::string& file_;
  const urdf::ModelInterface& urdf_;
  const std::vector<std::string>& joint_order_;
};

std::string JoinMessages(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) {
    std::string line = m;
    for (char& ch : line)
      if (ch == '\n' || ch == '\r') ch = ' ';
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out.empty() ? "urdfdom could not parse the file" : out;
}

}  // namespace

RobotModel LoadUrdfFromString(const std::string& xml, const std::string& source_path) {
  const std::vector<std::string> joint_order = Prevalidator(source_path).run(xml);

  urdf::ModelInterfaceSharedPtr parsed;
  std::vector<std::string> messages;
  {
    std::lock_guard<std::mutex> lock(ConsoleMutex());
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.errors.push_back(e.what());
      parsed.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    messages = handler.errors;
  }
  if (!parsed || !messages.empty()) ThrowUserError(source_path, "urdfdom", JoinMessages(messages));
  return Builder(source_path, *parsed, joint_order).build();
}

RobotModel LoadUrdf(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    ThrowUserError(path, "", "cannot open: file does not exist or is not a regular file");
  return LoadUrdfFromString(ReadFile(path), path);
}

}  // namespace tb
