#include "engine/model/inspect.h"

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/model/kinematics.h"

namespace tb {
namespace {

using Json = nlohmann::ordered_json;

std::string MovableJointList(const RobotModel& model) {
  std::string out;
  for (int d = 0; d < model.numDofs(); ++d) {
    if (!out.empty()) out += ", ";
    out += model.dofJoint(d).name;
  }
  return out.empty() ? "(none)" : out;
}

[[noreturn]] void ThrowUnknownJoint(const RobotModel& model, const std::string& name) {
  const int j = model.jointIndex(name);
  const std::string what = j >= 0 ? "joint '" + name + "' is fixed and has no value"
                                   : "unknown joint '" + name + "'";
  ThrowUserError("--q", "", what + "; joints are: " + MovableJointList(model));
}

Json Limit(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

}  // namespace

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    case JointType::kFixed: return "fixed";
  }
  return "fixed";
}

Eigen::VectorXd JointVectorFromMap(const RobotModel& model,
                                   const std::map<std::string, double>& q) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.numDofs());
  for (const auto& [name, value] : q) {
    const int j = model.jointIndex(name);
    if (j < 0 || model.joints[j].dof < 0) ThrowUnknownJoint(model, name);
    v[model.joints[j].dof] = value;
  }
  return v;
}

std::map<std::string, double> ParseJointValuesJson(const RobotModel& model,
                                                   const std::string& json_text) {
  JsonParseOptions options;
  options.lines = false;  // an option's text, not a file
  options.hint = "expected an object like {\"joint_name\": 0.5}";
  const JsonValue parsed = JsonDocument::Parse(json_text, "--q", options).root();
  if (!parsed.isObject())
    ThrowUserError("--q", "", "expected a JSON object like {\"joint_name\": 0.5}");
  std::map<std::string, double> out;
  for (const JsonValue& value : parsed.members()) {
    const std::string& name = value.key();
    const int j = model.jointIndex(name);
    if (j < 0 || model.joints[j].dof < 0) ThrowUnknownJoint(model, name);
    if (!value.isNumber()) value.fail("expected a number (rad or m), got " + value.dump());
    out[name] = value.asNumber();
  }
  return out;
}

std::string InspectJson(const RobotModel& model, const std::map<std::string, double>& q) {
  const Eigen::VectorXd qv = JointVectorFromMap(model, q);
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(model, qv, poses);

  Json out;
  out["robot"] = model.name;
  Json joints = Json::array();
  for (const Joint& j : model.joints) {
    Json e;
    e["name"] = j.name;
    e["type"] = JointTypeName(j.type);
    e["parent"] = model.links[j.parent_link].name;
    e["child"] = model.links[j.child_link].name;
    e["axis"] = {j.axis.x(), j.axis.y(), j.axis.z()};
    const bool limited = j.type == JointType::kRevolute || j.type == JointType::kPrismatic;
    e["lower"] = limited ? Limit(j.lower) : Json(nullptr);
    e["upper"] = limited ? Limit(j.upper) : Json(nullptr);
    e["effort"] = j.effort;
    e["velocity"] = j.velocity;
    joints.push_back(e);
  }
  out["joints"] = joints;
  Json links = Json::object();
  for (size_t i = 0; i < model.links.size(); ++i) {
    const Eigen::Vector3d p = poses[i].translation();
    Eigen::Quaterniond r(poses[i].linear());
    r.normalize();
    if (r.w() < 0.0) r.coeffs() = -r.coeffs();  // one sign, so scripts can compare
    Json e;
    e["position"] = {p.x(), p.y(), p.z()};
    e["quaternion"] = {r.w(), r.x(), r.y(), r.z()};
    links[model.links[i].name] = e;
  }
  out["links"] = links;
  return out.dump(2) + "\n";
}

}  // namespace tb
