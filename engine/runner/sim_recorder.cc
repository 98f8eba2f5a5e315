#include "engine/runner/sim_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/error.h"

namespace tb {

bool IsBuiltinStreamCategory(const std::string& name) {
  for (const char* c : kBuiltinStreamCategories)
    if (name == c) return true;
  return false;
}

namespace {

std::string CategoryList() {
  std::string s;
  for (const char* c : kBuiltinStreamCategories) s += (s.empty() ? "" : ", ") + std::string(c);
  return s;
}

// "rad" for revolute joints, "m" for prismatic, with a suffix for rates.
std::vector<std::string> DofUnits(const RobotModel& m, const char* suffix) {
  std::vector<std::string> units(size_t(m.numDofs()), "rad");
  for (const Joint& j : m.joints)
    if (j.dof >= 0 && j.type == JointType::kPrismatic) units[size_t(j.dof)] = "m";
  for (std::string& u : units) u += suffix;
  return units;
}

std::vector<std::string> DofNames(const RobotModel& m) {
  std::vector<std::string> names(size_t(m.numDofs()));
  for (const Joint& j : m.joints)
    if (j.dof >= 0) names[size_t(j.dof)] = j.name;
  return names;
}

}  // namespace

SimRecorder::SimRecorder(Simulation& sim) : sim_(sim) {}

SimRecorder::~SimRecorder() {
  if (hook_ >= 0 && !orphaned_) sim_.removeHook(hook_);
}

void SimRecorder::create(const std::string& dir, RecordingInfo info, const SimRecorderOptions& options) {
  options_ = options;
  if (options_.every_steps < 1) options_.every_steps = 1;
  for (const std::string& c : options_.categories)
    if (!IsBuiltinStreamCategory(c))
      ThrowUserError("record", c, "unknown stream; use one of " + CategoryList());
  auto wants = [&](const char* c) {
    return options_.categories.empty() ||
           std::find(options_.categories.begin(), options_.categories.end(), c) != options_.categories.end();
  };

  // resolve links before touching the folder so a typo leaves nothing behind
  links_.clear();
  std::vector<std::string> link_names;
  if (wants("link_poses")) {
    if (options_.links.empty()) {
      for (int r = 0; r < sim_.numRobots(); ++r) {
        const SimRobot& robot = sim_.robot(r);
        if (robot.model.links.empty()) continue;
        links_.push_back({r, int(robot.model.links.size()) - 1});
        link_names.push_back(robot.desc.name + "/" + robot.model.links.back().name);
      }
    } else {
      for (const std::string& spec : options_.links) {
        size_t slash = spec.find('/');
        int r = slash == std::string::npos ? -1 : sim_.findRobot(spec.substr(0, slash));
        int l = r < 0 ? -1 : sim_.robot(r).model.linkIndex(spec.substr(slash + 1));
        if (l < 0) ThrowUserError("links", spec, "no such robot link; write \"robot/link\", e.g. \"sawyer/tool_cloth\"");
        links_.push_back({r, l});
        link_names.push_back(spec);
      }
    }
  }
  // the pairs asked for must name groups of this scene (an unknown one would
  // record zeros that look like "no contact"); the default pairs are those
  // of {tool, robot} x {person, bed} the scene has
  pair_names_ = options_.contact_pairs;
  const World& world = sim_.world();
  for (const auto& [a, b] : pair_names_)
    for (const std::string& g : {a, b})
      if (world.groupId(g) < 0) {
        std::string known;
        for (GroupId id = 0; id < world.groupCount(); ++id) known += (id ? ", " : "") + world.groupName(id);
        ThrowUserError("contact_pairs", a + "-" + b, "unknown contact group '" + g + "'; this scene has: " + known);
      }
  if (options_.contact_pairs.empty())
    for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
             {"tool", "person"}, {"robot", "person"}, {"tool", "bed"}, {"robot", "bed"}})
      if (world.groupId(a) >= 0 && world.groupId(b) >= 0) pair_names_.emplace_back(a, b);

  const double physics_hz = 1.0 / sim_.world().options().timestep;
  const double rate = physics_hz / options_.every_steps;
  info.rates_hz["physics"] = physics_hz;
  info.rates_hz["record"] = rate;
  writer_.create(dir, info, options_.writer);
  created_ = true;

  time_stream_ = writer_.addStream("time", StreamKind::kTime, {"t"}, {"s"}, rate);
  robots_.clear();
  for (int r = 0; r < sim_.numRobots(); ++r) {
    const SimRobot& robot = sim_.robot(r);
    RobotStreams rs;
    rs.robot = r;
    const std::vector<std::string> names = DofNames(robot.model);
    const std::string& n = robot.desc.name;
    if (wants("joint_positions"))
      rs.q = writer_.addStream("joint_positions." + n, StreamKind::kJointPositions, names, DofUnits(robot.model, ""), rate);
    if (wants("joint_velocities"))
      rs.qd = writer_.addStream("joint_velocities." + n, StreamKind::kJointVelocities, names,
                                DofUnits(robot.model, "/s"), rate);
    if (wants("joint_targets"))
      rs.target = writer_.addStream("joint_targets." + n, StreamKind::kJointTargets, names, DofUnits(robot.model, ""), rate);
    if (wants("tracking_error"))
      rs.error = writer_.addStream("tracking_error." + n, StreamKind::kCustom, names, DofUnits(robot.model, ""), rate);
    robots_.push_back(rs);
  }
  pose_stream_ = -1;
  if (!links_.empty()) {
    std::vector<std::string> cols, units;
    for (const std::string& ln : link_names) {
      for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
        cols.push_back(ln + "." + c);
        units.push_back(c[0] == 'q' ? "" : "m");
      }
    }
    pose_stream_ = writer_.addStream("link_poses", StreamKind::kLinkPoses, cols, units, rate);
  }
  contact_stream_ = -1;
  if (wants("contact_forces") && !pair_names_.empty()) {
    std::vector<std::string> cols, units;
    for (const auto& [a, b] : pair_names_) {
      for (const char* c : {"fx", "fy", "fz", "normal", "count"}) {
        cols.push_back(a + "-" + b + "." + c);
        units.push_back(std::strcmp(c, "count") == 0 ? "" : "N");
      }
    }
    contact_stream_ = writer_.addStream("contact_forces", StreamKind::kContactForces, cols, units, rate);
  }
}

int SimRecorder::addStream(const std::string& name, StreamKind kind, const std::vector<std::string>& columns,
                           const std::vector<std::string>& units, RowFill fill) {
  if (!created_ || started_) throw std::logic_error("SimRecorder::addStream: call after create(), before start()");
  const double rate = 1.0 / sim_.world().options().timestep / options_.every_steps;
  int id = writer_.addStream(name, kind, columns, units, rate);
  custom_.push_back({id, std::move(fill)});
  return id;
}

int SimRecorder::addEventStream(const std::string& name, StreamKind kind, const std::vector<std::string>& columns,
                                const std::vector<std::string>& units) {
  if (!created_ || started_) throw std::logic_error("SimRecorder::addEventStream: call after create(), before start()");
  return writer_.addStream(name, kind, columns, units, 0.0);
}

void SimRecorder::append(int stream, const double* row) { writer_.append(stream, row); }

void SimRecorder::start() {
  if (!created_) throw std::logic_error("SimRecorder::start: create() first");
  if (started_) return;
  size_t widest = 1;
  for (int i = 0; i < writer_.streamCount(); ++i) widest = std::max(widest, writer_.stream(i).columns.size());
  row_.assign(widest, 0.0);
  pairs_.clear();
  for (const auto& [a, b] : pair_names_) pairs_.push_back({sim_.world().groupId(a), sim_.world().groupId(b)});
  writer_.start();
  started_ = true;
  first_t_ = last_t_ = sim_.world().time();
  hook_ = sim_.addObserver([this](Simulation& s) { observe(s); });
}

void SimRecorder::observe(const Simulation& sim) {
  if (++step_counter_ % options_.every_steps != 0) return;
  const World& w = sim.world();
  double* row = row_.data();
  const double t = w.time();
  last_t_ = t;
  row[0] = t;
  writer_.append(time_stream_, row);
  for (const RobotStreams& rs : robots_) {
    const int wi = sim.robot(rs.robot).world_index;
    const Eigen::VectorXd& q = w.q(wi);
    if (rs.q >= 0) writer_.append(rs.q, q.data());
    if (rs.qd >= 0) writer_.append(rs.qd, w.qd(wi).data());
    const Eigen::VectorXd& target = w.jointTargets(wi);
    if (rs.target >= 0) writer_.append(rs.target, target.data());
    if (rs.error >= 0) {
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        const double e = target[j] - q[j];
        row[j] = e;
        err_sq_sum_ += e * e;
        err_max_ = std::max(err_max_, std::abs(e));
      }
      err_count_ += q.size();
      writer_.append(rs.error, row);
    }
  }
  if (pose_stream_ >= 0) {
    double* p = row;
    for (const LinkRef& l : links_) {
      const Eigen::Isometry3d pose = w.linkPose(sim.robot(l.robot).world_index, l.link);
      const Eigen::Quaterniond qt(pose.linear());
      p[0] = pose.translation().x();
      p[1] = pose.translation().y();
      p[2] = pose.translation().z();
      p[3] = qt.w();
      p[4] = qt.x();
      p[5] = qt.y();
      p[6] = qt.z();
      p += 7;
    }
    writer_.append(pose_stream_, row);
  }
  if (contact_stream_ >= 0) {
    double* p = row;
    for (const PairRef& pr : pairs_) {
      const ContactTotal c = w.contactTotal(pr.a, pr.b);
      p[0] = c.force_on_a.x();
      p[1] = c.force_on_a.y();
      p[2] = c.force_on_a.z();
      p[3] = c.force;
      p[4] = double(c.count);
      p += 5;
    }
    writer_.append(contact_stream_, row);
  }
  for (const Custom& c : custom_) {
    c.fill(sim, row);
    writer_.append(c.id, row);
  }
  ++rows_;
}

void SimRecorder::mark(std::string_view text) {
  if (started_ && !closed_ && !orphaned_) writer_.mark(sim_.world().time(), text);
}

void SimRecorder::close() {
  if (hook_ >= 0) sim_.removeHook(hook_);
  hook_ = -1;
  if (started_ && !closed_) writer_.close();
  closed_ = true;
}

void SimRecorder::orphan() {
  hook_ = -1;
  orphaned_ = true;
  if (started_ && !closed_) writer_.close();
  closed_ = true;
}

double SimRecorder::rmsTrackingError() const {
  return err_count_ ? std::sqrt(err_sq_sum_ / double(err_count_)) : 0.0;
}

double SimRecorder::maxTrackingError() const { return err_max_; }

}  // namespace tb
