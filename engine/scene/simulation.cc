#include "engine/scene/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"

namespace tb {

Simulation::Simulation(SceneDesc desc, const SimulationOptions& options)
    : desc_(std::move(desc)), options_(options), control_(options.timestep) {
  {
    std::set<std::string> groups = {"ground", kPersonGroup};
    for (const ObjectDesc& o : desc_.objects) groups.insert(o.group);
    for (const RobotDesc& rd : desc_.robots) {
      groups.insert(rd.group);
      for (const auto& [link, g] : rd.link_groups) groups.insert(g);
    }
    if (groups.size() > size_t(kMaxContactGroups))
      ThrowUserError(desc_.source_path, "objects",
                     std::to_string(groups.size()) + " contact groups (each object's \"group\", its name by default); "
                     "at most " + std::to_string(kMaxContactGroups) + ": give objects shared \"group\" names");
  }
  scene_ = std::make_unique<SceneRuntime>(desc_);
  for (const RobotDesc& rd : desc_.robots) {
    SimRobot r;
    r.desc = rd;
    r.model = LoadUrdf(rd.urdf_path);
    for (const auto& [name, value] : rd.initial_joints) {
      int j = r.model.jointIndex(name);
      if (j < 0 || r.model.joints[size_t(j)].dof < 0) {
        std::vector<std::string> movable;
        for (const Joint& jt : r.model.joints)
          if (jt.dof >= 0) movable.push_back(jt.name);
        const std::string near = DidYouMean(name, movable);
        ThrowUserError(desc_.source_path, "robots '" + rd.name + "'.joints." + name,
                       "no movable joint of that name in " + rd.urdf_path + (near.empty() ? "" : "; " + near));
      }
      (void)value;
    }
    for (const auto& [link, group] : rd.link_groups)
      if (r.model.linkIndex(link) < 0) {
        std::vector<std::string> names;
        for (const Link& l : r.model.links) names.push_back(l.name);
        const std::string near = DidYouMean(link, names);
        ThrowUserError(desc_.source_path, "robots '" + rd.name + "'.link_groups." + link,
                       "no link of that name in " + rd.urdf_path + (near.empty() ? "" : "; " + near));
      }
    for (size_t l = 0; l < r.model.links.size(); ++l) {
      const Link& link = r.model.links[l];
      r.link_pick.push_back(scene_->addPickable(rd.name + "/" + link.name, "robot"));
      // meshes load here, so a bad one is named with its URDF and link
      auto named = [&](const Geometry& g, const char* what, auto load) {
        try {
          return load();
        } catch (const UserError& e) {
          throw UserError(rd.urdf_path + ": link '" + link.name + "': " + what + " mesh '" + g.mesh_path +
                          "': " + e.what());
        }
      };
      std::vector<int> meshes;
      for (const Geometry& g : link.visuals)
        meshes.push_back(named(g, "visual", [&] { return MeshForGeometry(scene_->meshes(), g); }));
      for (const Geometry& g : link.collisions)
        if (g.type == GeometryType::kMesh) named(g, "collision", [&] { return mesh_cache_.get(g.mesh_path).get(); });
      r.visual_mesh.push_back(std::move(meshes));
    }
    robots_.push_back(std::move(r));
  }
  build();
}

Simulation::~Simulation() = default;

int Simulation::findRobot(const std::string& name) const {
  for (size_t i = 0; i < robots_.size(); ++i)
    if (robots_[i].desc.name == name) return int(i);
  return -1;
}

void Simulation::build() {
  WorldOptions wo;
  wo.timestep = options_.timestep;
  wo.collision_bits = options_.collision_bits;
  wo.split_spaces = options_.split_spaces;
  // the caller's explicit choice, else the scene's
  wo.stepper = options_.stepper != Stepper::kAuto ? options_.stepper : desc_.stepper;
  wo.contact_solver = options_.contact_solver;
  world_ = std::make_unique<World>(wo);
  stats_.clear();
  if (desc_.ground) world_->addGroundPlane("ground", 0.0);
  object_bodies_.clear();
  for (const ObjectDesc& o : desc_.objects) {
    BodySpec spec;
    spec.name = o.name;
    spec.group = o.group;
    spec.pose = o.pose;
    spec.type = o.dynamic ? BodyType::kDynamic : BodyType::kStatic;
    spec.mass = o.mass;
    CollisionShape shape;
    shape.geometry = o.geometry;
    shape.geometry.origin = Eigen::Isometry3d::Identity();
    if (o.geometry.type == GeometryType::kMesh) shape.mesh = mesh_cache_.get(o.geometry.mesh_path).get();
    spec.shapes.push_back(shape);
    object_bodies_.push_back(world_->addBody(spec));
  }
  if (desc_.person.present) {
    for (const PersonPart& p : scene_->person().parts) {
      BodySpec spec;
      spec.name = PersonBodyName(p.name);
      spec.group = kPersonGroup;
      spec.pose = p.geometry.origin;
      spec.type = BodyType::kStatic;
      CollisionShape shape;
      shape.geometry = p.geometry;
      shape.geometry.origin = Eigen::Isometry3d::Identity();
      spec.shapes.push_back(shape);
      world_->addBody(spec);
    }
    world_->setGroupCompliance(kPersonGroup, desc_.person.skin_stiffness_N_m, desc_.person.skin_damping_N_s_m);
  }
  for (SimRobot& r : robots_) {
    RobotOptions ro;
    ro.group = r.desc.group;
    for (const auto& lg : r.desc.link_groups) ro.link_groups.push_back(lg);
    ro.kinematic = r.desc.drive.kinematic;
    ro.compliant_link = r.desc.drive.compliant_link;
    ro.wrist_stiffness = r.desc.drive.wrist_stiffness;
    ro.wrist_damping = r.desc.drive.wrist_damping;
    ro.wrist_from_arm = r.desc.drive.wrist_from_arm;
    ro.wrist_gain_timestep = r.desc.drive.wrist_gain_timestep;
    ro.compliant_whole_group = r.desc.drive.compliant_whole_group;
    ro.mesh_lookup = [this](const std::string& path) -> const MeshData* { return mesh_cache_.get(path).get(); };
    Eigen::VectorXd q0 = Eigen::VectorXd::Zero(r.model.numDofs());
    for (const auto& [name, value] : r.desc.initial_joints) q0[r.model.joints[size_t(r.model.jointIndex(name))].dof] = value;
    r.world_index = world_->addRobot(r.model, r.desc.base_pose, q0, ro);
  }
  try {
    world_->prepare();  // the stepper decided now: a joint-space request the scene cannot honour is refused here
  } catch (const std::invalid_argument& e) {
    ThrowUserError(desc_.source_path, "stepper", e.what());
  }
}

void Simulation::setStepper(Stepper stepper) {
  const Stepper old = options_.stepper;
  options_.stepper = stepper;
  try {
    reset();
  } catch (const UserError&) {
    options_.stepper = old;
    reset();
    throw;
  }
}

const char* Simulation::stepperName() const { return world_->jointSpaceActive() ? "joint_space" : "ode"; }

std::string Simulation::stepperNote() const {
  const Stepper chosen = options_.stepper != Stepper::kAuto ? options_.stepper : desc_.stepper;
  if (chosen != Stepper::kAuto || world_->jointSpaceActive()) return "";
  return "scene '" + desc_.name + "': " + world_->stepperReason();
}

std::string SolverStatsJson(const World& world) {
  const SolverStats& s = world.solverStats();
  char residual[32] = "null";  // (NaN from a diverged solve is no JSON number)
  if (std::isfinite(s.worst_residual)) std::snprintf(residual, sizeof residual, "%.6g", s.worst_residual);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"stepper\": \"%s\", \"solves\": %llu, \"unconverged\": %llu, \"worst_residual\": %s, "
                "\"fallbacks\": %llu, \"sweeps_per_solve\": %.6g, \"max_sweeps\": %d, \"max_rows\": %d, "
                "\"joint_space_steps\": %llu, \"ode_steps\": %llu}",
                world.jointSpaceActive() ? "joint_space" : "ode", (unsigned long long)s.solves,
                (unsigned long long)s.unconverged, residual, (unsigned long long)s.fallbacks,
                s.solves ? double(s.sweeps) / double(s.solves) : 0.0, s.max_sweeps, s.max_rows,
                (unsigned long long)s.joint_space_steps, (unsigned long long)s.ode_steps);
  return buf;
}

void Simulation::reset() {
  endDrag();
  build();
  control_.reset();
}

StepStatus Simulation::step() {
  if (world_->diverged()) return StepStatus::kDiverged;
  for (size_t i = 0; i < hooks_.size(); ++i)
    if (hooks_[i].controller) hooks_[i].fn(*this);
  StepStatus s = world_->step();
  if (s == StepStatus::kDiverged) control_.markDiverged();
  accumulateContacts();
  for (size_t i = 0; i < hooks_.size(); ++i)
    if (!hooks_[i].controller) hooks_[i].fn(*this);
  return s;
}

int Simulation::advance(double wall_dt) {
  if (drag_.active && !control_.paused() && drag_.robot >= 0)
    world_->setPerturbation(drag_.body, drag_.local_point, drag_.target, options_.drag_stiffness);
  StepPlan plan = control_.advance(wall_dt);
  int done = 0;
  for (int i = 0; i < plan.steps; ++i) {
    if (step() == StepStatus::kDiverged) break;
    ++done;
  }
  return done;
}

void Simulation::accumulateContacts() {
  // per-step totals per unordered group pair
  const auto& contacts = world_->contacts();
  if (contacts.empty()) return;
  struct Acc { GroupId a, b; double f; };
  Acc local[16];
  int n = 0;
  for (const Contact& c : contacts) {
    GroupId a = std::min(c.group_a, c.group_b), b = std::max(c.group_a, c.group_b);
    int k = 0;
    while (k < n && !(local[k].a == a && local[k].b == b)) ++k;
    if (k == n) {
      if (n == 16) continue;
      local[n++] = {a, b, 0.0};
    }
    local[k].f += std::abs(c.normal_force);
  }
  for (int k = 0; k < n; ++k) {
    const std::string& ga = world_->groupName(local[k].a);
    const std::string& gb = world_->groupName(local[k].b);
    auto it = std::find_if(stats_.begin(), stats_.end(),
                           [&](const GroupPairStats& s) { return s.group_a == ga && s.group_b == gb; });
    if (it == stats_.end()) {
      stats_.push_back({ga, gb, 0, 0, 0});
      it = stats_.end() - 1;
    }
    it->steps_in_contact += 1;
    it->sum_force += local[k].f;
    it->max_force = std::max(it->max_force, local[k].f);
  }
}

void Simulation::appendDrawList(DrawList& out, bool draw_contacts) const {
  const size_t first = out.items.size();
  scene_->appendStatic(out);  // scene objects first, in file order, then the person
  for (size_t i = 0; i < desc_.objects.size(); ++i) {
    if (!desc_.objects[i].dynamic) continue;
    // dynamic objects: replace the static pose by the body's current one
    Eigen::Matrix4d m = world_->bodyPose(object_bodies_[i]).matrix();
    const Geometry& g = desc_.objects[i].geometry;
    if (g.type == GeometryType::kMesh) m = m * Eigen::Vector4d(g.mesh_scale.x(), g.mesh_scale.y(), g.mesh_scale.z(), 1).asDiagonal();
    out.items[first + i].model = m.cast<float>();
  }
  for (const SimRobot& r : robots_) {
    for (size_t l = 0; l < r.model.links.size(); ++l) {
      Eigen::Isometry3d pose = world_->linkPose(r.world_index, int(l));
      const auto& visuals = r.model.links[l].visuals;
      for (size_t v = 0; v < visuals.size(); ++v) {
        DrawItem it;
        it.mesh = r.visual_mesh[l][v];
        Eigen::Matrix4d m = (pose * visuals[v].origin).matrix();
        if (visuals[v].type == GeometryType::kMesh)
          m = m * Eigen::Vector4d(visuals[v].mesh_scale.x(), visuals[v].mesh_scale.y(), visuals[v].mesh_scale.z(), 1)
                      .asDiagonal();
        it.model = m.cast<float>();
        it.color = visuals[v].rgba;
        it.pick_id = r.link_pick[l];
        out.items.push_back(it);
      }
    }
  }
  if (draw_contacts) {
    for (const Contact& c : world_->contacts()) {
      Eigen::Vector3f p = c.position.cast<float>();
      // arrow length 1 cm per N, capped at 30 cm
      double len = std::min(0.3, 0.01 * std::abs(c.normal_force));
      Eigen::Vector3f tip = (c.position + c.normal * len).cast<float>();
      out.overlay_lines.push_back({p, tip, Eigen::Vector4f(1.0f, 0.3f, 0.2f, 1.0f)});
      out.overlay_lines.push_back({p - Eigen::Vector3f(0.01f, 0, 0), p + Eigen::Vector3f(0.01f, 0, 0), {1, 1, 0, 1}});
      out.overlay_lines.push_back({p - Eigen::Vector3f(0, 0.01f, 0), p + Eigen::Vector3f(0, 0.01f, 0), {1, 1, 0, 1}});
    }
  }
  if (drag_.active) {
    out.overlay_lines.push_back({dragPoint().cast<float>(), drag_.target.cast<float>(), Eigen::Vector4f(1, 0.9f, 0.2f, 1)});
    Eigen::Vector3f t = drag_.target.cast<float>();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3f d = Eigen::Vector3f::Zero();
      d[k] = 0.015f;
      out.overlay_lines.push_back({t - d, t + d, Eigen::Vector4f(1, 0.9f, 0.2f, 1)});
    }
  }
}

PickTarget Simulation::pickTarget(int pick_id) const {
  PickTarget t;
  for (size_t r = 0; r < robots_.size(); ++r)
    for (size_t l = 0; l < robots_[r].link_pick.size(); ++l)
      if (robots_[r].link_pick[l] == pick_id) {
        t.robot = int(r);
        t.link = int(l);
        t.body = world_->linkBody(robots_[r].world_index, int(l));
        return t;
      }
  return t;
}

bool Simulation::beginDrag(int pick_id, const Eigen::Vector3d& world_point) {
  PickTarget t = pickTarget(pick_id);
  if (t.robot < 0) return false;
  drag_.active = true;
  drag_.robot = t.robot;
  drag_.link = t.link;
  drag_.body = t.body;
  // the grabbed point in the body frame (for the spring) and in the link frame (for IK)
  Eigen::Isometry3d body_pose = world_->bodyPose(t.body);
  drag_.local_point = body_pose.inverse() * world_point;
  drag_.target = world_point;
  const SimRobot& r = robots_[size_t(t.robot)];
  IkOptions opt;
  opt.max_iterations = 30;
  opt.rest_gain = 0.0;
  drag_ik_ = std::make_unique<IkSolver>(r.model, opt);
  opt.random_restarts = 16;
  drag_ik_restarts_ = std::make_unique<IkSolver>(r.model, opt);
  drag_q_ = world_->q(r.world_index);
  return true;
}

Eigen::Vector3d Simulation::dragPoint() const {
  if (!drag_.active) return Eigen::Vector3d::Zero();
  return world_->bodyPose(drag_.body) * drag_.local_point;
}

void Simulation::dragTo(const Eigen::Vector3d& target) {
  if (!drag_.active) return;
  drag_.target = target;
  if (control_.paused()) {
    // IK: the grabbed point on its link follows the target (root frame of the URDF)
    SimRobot& r = robots_[size_t(drag_.robot)];
    Eigen::Isometry3d link_world = world_->linkPose(r.world_index, drag_.link);
    Eigen::Vector3d point_in_link = link_world.inverse() * dragPoint();
    IkTarget t;
    t.link = drag_.link;
    t.point_in_link = point_in_link;
    t.position = r.desc.base_pose.inverse() * target;
    t.position_only = true;
    drag_q_ = world_->q(r.world_index);
    const IkResult first = drag_ik_->solve(t, drag_q_);
    if (!first.success) {
      // stalled (a joint at its limit pushing the wrong way, or the target
      // too far for one step): try other starts and keep the better answer,
      // so a reachable target is reached even if the arm has to swing round
      Eigen::VectorXd q2 = world_->q(r.world_index);
      const IkResult second = drag_ik_restarts_->solve(t, q2);
      if (second.position_error < first.position_error - 1e-4) drag_q_ = q2;
    }
    setJointPositions(drag_.robot, drag_q_);
  } else {
    world_->setPerturbation(drag_.body, drag_.local_point, drag_.target, options_.drag_stiffness);
  }
}

void Simulation::endDrag() {
  if (drag_.active && world_) world_->clearPerturbation();
  drag_.active = false;
  drag_ik_.reset();
  drag_ik_restarts_.reset();
}

int Simulation::twistDof() const {
  if (!drag_.active || drag_.robot < 0) return -1;
  const SimRobot& r = robots_[size_t(drag_.robot)];
  const RobotModel& m = r.model;
  auto pose = [&](int l) { return world_->linkPose(r.world_index, l); };
  // climb fixed joints to the first link that moves (a hand on a fixed joint)
  int link = drag_.link;
  while (link >= 0 && m.links[size_t(link)].parent_joint >= 0 && m.joints[size_t(m.links[size_t(link)].parent_joint)].dof < 0)
    link = m.joints[size_t(m.links[size_t(link)].parent_joint)].parent_link;
  if (link < 0) return -1;
  // candidates: the link's own joint and the joints of its children; the one
  // whose axis runs most along the link (link origin -> child origin) wins
  int best = -1;
  double best_cos = std::cos(40.0 * 3.14159265358979323846 / 180.0);
  auto consider = [&](int j, const Eigen::Vector3d& along) {
    const Joint& jt = m.joints[size_t(j)];
    if (jt.dof < 0 || along.norm() < 1e-6) return;
    const Eigen::Vector3d axis = pose(jt.child_link).linear() * jt.axis;
    const double c = std::abs(axis.normalized().dot(along.normalized()));
    if (c > best_cos) {
      best_cos = c;
      best = jt.dof;
    }
  };
  const Eigen::Vector3d origin = pose(link).translation();
  Eigen::Vector3d child_dir = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].parent_link != link) continue;
    child_dir = pose(m.joints[j].child_link).translation() - origin;
    consider(int(j), child_dir);
  }
  const int own = m.links[size_t(link)].parent_joint;
  if (own >= 0) {
    const Eigen::Vector3d from_parent = origin - pose(m.joints[size_t(own)].parent_link).translation();
    consider(own, child_dir.norm() > 1e-6 ? child_dir : from_parent);
  }
  return best;
}

int Simulation::twistDrag(double angle_rad) {
  const int dof = twistDof();
  if (dof < 0) return -1;
  const SimRobot& r = robots_[size_t(drag_.robot)];
  const Joint& j = r.model.dofJoint(dof);
  Eigen::VectorXd q = world_->q(r.world_index);
  q[dof] += angle_rad;
  if (j.type != JointType::kContinuous) q[dof] = std::clamp(q[dof], j.lower, j.upper);
  setJointPositions(drag_.robot, q);
  return dof;
}

void Simulation::setJointPositions(int robot, const Eigen::VectorXd& q) {
  SimRobot& r = robots_[size_t(robot)];
  world_->setRobotConfiguration(r.world_index, q);
  world_->setJointTargets(r.world_index, q);
}

int Simulation::addController(StepHook hook) {
  hooks_.push_back({next_hook_id_, true, std::move(hook)});
  return next_hook_id_++;
}

int Simulation::addObserver(StepHook hook) {
  hooks_.push_back({next_hook_id_, false, std::move(hook)});
  return next_hook_id_++;
}

void Simulation::removeHook(int id) {
  hooks_.erase(std::remove_if(hooks_.begin(), hooks_.end(), [id](const Hook& h) { return h.id == id; }), hooks_.end());
}

std::string Simulation::statusMessage() const {
  if (world_->diverged()) return "simulation stopped: " + world_->divergenceMessage();
  return control_.paused() ? "paused" : "running";
}

}  // namespace tb
