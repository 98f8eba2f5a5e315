#include "engine/workflows/ami/multijoint_task.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/motion/fourier.h"
#include "engine/motion/sodtw.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"
#include "engine/workflows/ami/arm_retarget.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/joint_recording.h"
#include "engine/workflows/ami/multijoint.h"
#include "engine/workflows/ami/people.h"
#include "engine/workflows/ami/task.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace fs = std::filesystem;

namespace {

constexpr double kSample = kAmiSamplePeriod;
constexpr double kTwoPi = 6.28318530717958647692;

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// The recording's columns in `joints`' order; UserError naming the file.
Eigen::MatrixXd Columns(const JointRecording& r, const std::vector<std::string>& joints, const std::string& source) {
  Eigen::MatrixXd m(r.samples(), static_cast<Eigen::Index>(joints.size()));
  for (size_t j = 0; j < joints.size(); ++j) {
    const int c = r.column(joints[j]);
    if (c < 0) {
      std::string have;
      for (size_t k = 0; k < r.joints.size(); ++k) have += (k ? ", " : "") + r.joints[k];
      ThrowUserError(source, "line 1", "no column '" + joints[j] + "' (the GRU model's joints; columns: " + have + ")");
    }
    m.col(static_cast<Eigen::Index>(j)) = r.angles.col(c);
  }
  return m;
}

}  // namespace

void ValidateAmiMultiJointConfig(const AmiMultiJointConfig& c, const std::string& file,
                                 const std::function<std::string(const std::string&)>& place) {
  if (c.model.empty()) ThrowUserError(file, place("model"), "required: the GRU generator (from ami gru train), without extension");
  if (c.person_path.empty()) ThrowUserError(file, place("person"), "required: the person's recording (CSV or .skeleton)");
  if (!(c.class_average >= 0) || !std::isfinite(c.class_average) || c.class_average > 1e9)
    ThrowUserError(file, place("class_average"), "must be a cost >= 0 (0: the generated normal class's)");
  if (c.patience < 1 || c.patience > 1000) ThrowUserError(file, place("patience"), "must be a whole number from 1 to 1000");
  if (!(c.amplitude_min > 0) || !(c.amplitude_min <= 1) || !(c.amplitude_max >= 1) || c.amplitude_max > 10)
    ThrowUserError(file, place("amplitude_min"), "need 0 < amplitude_min <= 1 <= amplitude_max <= 10");
  if (!(c.frequency_min > 0) || !(c.frequency_min <= 1) || !(c.frequency_max >= 1) || c.frequency_max > 10)
    ThrowUserError(file, place("frequency_min"), "need 0 < frequency_min <= 1 <= frequency_max <= 10");
  if (!c.person_arm.empty() && c.person_arm != "right" && c.person_arm != "left")
    ThrowUserError(file, place("person_arm"), "expected right or left, got '" + c.person_arm + "'");
  if (!(c.skeleton_trim_s >= 0) || c.skeleton_trim_s > 1e4)
    ThrowUserError(file, place("skeleton_trim_s"), "must be a number of seconds >= 0");
}

std::string AmiMultiJointDriverJson(const AmiMultiJointConfig& c) {
  auto abs = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
  nlohmann::json j;
  j["type"] = "ami_multijoint";
  j["model"] = abs(c.model);
  j["person"] = abs(c.person_path);
  if (!c.default_path.empty()) j["default"] = abs(c.default_path);
  if (!c.rules_path.empty()) j["rules"] = abs(c.rules_path);
  j["class_average"] = c.class_average;
  j["patience"] = c.patience;
  j["amplitude_min"] = c.amplitude_min;
  j["amplitude_max"] = c.amplitude_max;
  j["frequency_min"] = c.frequency_min;
  j["frequency_max"] = c.frequency_max;
  if (!c.person_arm.empty()) j["person_arm"] = c.person_arm;
  if (c.skeleton_trim_s > 0) j["skeleton_trim_s"] = c.skeleton_trim_s;
  return j.dump();
}

// ---- the task ------------------------------------------------------------------------

AmiMultiJointTask::AmiMultiJointTask(AmiMultiJointConfig config, std::string source)
    : config_(std::move(config)), source_(std::move(source)) {
  const std::string named = source_.empty() ? std::string() : " (named by " + source_ + ": driver)";
  try {
    gru_ = std::make_unique<AmiGruGenerator>(AmiGruGenerator::Load(config_.model));
    joints_ = gru_->joints();
    const std::string rules = config_.rules_path.empty() ? AssetsDir() + "/ami/fuzzy_rules.json" : config_.rules_path;
    fuzzy_ = FuzzyEngine::Load(rules);
    if (fuzzy_.input("cost") != 0 || fuzzy_.input("range") != 1 || fuzzy_.output("amplitude") < 0 ||
        fuzzy_.output("frequency") < 0)
      ThrowUserError(rules, "inputs", "the loop needs inputs 'cost' then 'range' and outputs 'amplitude' and 'frequency'");
    person_is_skeleton_ = IsSkeletonPath(config_.person_path);
    if (!person_is_skeleton_) {
      const JointRecording p = LoadJointRecording(config_.person_path);
      person_ = Columns(p, joints_, config_.person_path);
    }
    if (config_.default_path.empty()) {
      default_ = FistBumpReference(FistBumpSpeed::kNormal, kFistBumpSamples).sample();
      if (static_cast<int>(joints_.size()) != 4 || joints_ != kZenoArmJoints)
        ThrowUserError(config_.model + ".generator.json", "joints",
                       "the generated fist bump drives the 4 Zeno arm joints; give a \"default\" motion for these joints");
    } else {
      const JointRecording d = LoadJointRecording(config_.default_path);
      default_ = Columns(d, joints_, config_.default_path);
    }
  } catch (const UserError& e) {
    throw UserError(std::string(e.what()) + named);
  }
}

AmiMultiJointTask::~AmiMultiJointTask() = default;

double AmiMultiJointTask::duration() const {
  return person_.rows() > 0 ? static_cast<double>(person_.rows()) * kSample : 30.0;
}

Eigen::MatrixXd AmiMultiJointTask::makeReference(const Eigen::VectorXd& inputs) const {
  const Eigen::MatrixXd y = gru_->generate(inputs, kFistBumpSamples);
  const double w = FeatureFrequency(inputs, static_cast<int>(joints_.size()));
  const int M = std::clamp(static_cast<int>(std::lround(kTwoPi / std::max(w, 1e-3))), 8, kFistBumpSamples);
  // the second cycle when there is one: past the GRU's first steps from a zero state
  Eigen::MatrixXd cycle = 2 * M <= y.rows() ? Eigen::MatrixXd(y.middleRows(M, M)) : Eigen::MatrixXd(y.topRows(M));
  for (Eigen::Index j = 0; j < cycle.cols(); ++j)
    cycle.col(j) = cycle.col(j).cwiseMax(lower_[j]).cwiseMin(upper_[j]);
  return cycle;
}

void AmiMultiJointTask::attach(Simulation& sim) {
  const SceneDesc& desc = sim.scene().desc();
  const std::string scene = desc.source_path.empty() ? std::string("scene") : desc.source_path;
  robot_ = FindAmiRobot(sim, "the multi-joint AMI loop");
  const SimRobot& robot = sim.robot(robot_);
  world_index_ = robot.world_index;
  const RobotModel& model = robot.model;
  const Eigen::VectorXd q_now = sim.world().q(world_index_);
  if (person_is_skeleton_) {
    const RetargetRobot rr = MakeRetargetRobot(model, desc.workflow.arm_links, q_now, scene);
    ArmRetargetOptions ro;
    ro.side = config_.person_arm;
    ro.trim_s = config_.skeleton_trim_s;
    person_ = Columns(LoadAmiRecording(config_.person_path, &rr, ro), joints_, config_.person_path);
  }
  if (person_.rows() < 2 * kFistBumpCycle)
    ThrowUserError(config_.person_path, "", std::to_string(person_.rows()) + " samples; the loop needs at least " +
                                                std::to_string(2 * kFistBumpCycle) + " (two cycles)");
  const int J = static_cast<int>(joints_.size());
  dofs_.clear();
  lower_.resize(J);
  upper_.resize(J);
  for (int j = 0; j < J; ++j) {
    const int ji = model.jointIndex(joints_[static_cast<size_t>(j)]);
    if (ji < 0 || model.joints[static_cast<size_t>(ji)].dof < 0)
      ThrowUserError(scene, "workflow.robot", "robot '" + robot.desc.name + "' has no joint '" + joints_[static_cast<size_t>(j)] +
                                                  "' (the GRU model's joints)");
    const Joint& jd = model.joints[static_cast<size_t>(ji)];
    dofs_.push_back(jd.dof);
    lower_[j] = std::isfinite(jd.lower) ? jd.lower : -1e9;
    upper_[j] = std::isfinite(jd.upper) ? jd.upper : 1e9;
  }
  // kappa from the default's ranges (Table I's idea), the phase joint the generator's
  kappa_ = RangeWeights(default_, 0.1);
  kappa_.maxCoeff(&range_joint_);
  inputs0_ = gru_->features(default_, config_.default_path.empty() ? "the generated fist bump" : config_.default_path);
  inputs_ = inputs0_;
  ref_ = makeReference(inputs_);
  first_ref_ = prev_ref_ = ref_;
  references_ = 1;
  ref_index_ = 0;
  const int pj = gru_->phaseJoint();
  FourierSeries s;
  FitHarmonicsAt(ref_.col(pj), kTwoPi / static_cast<double>(ref_.rows()), 3, s);
  tracker_ = std::make_unique<SodtwTracker>(ref_, kappa_, s.fundamentalPhase());
  const FourierFit pf = FitFourier(person_.col(pj), {}, config_.person_path + ": column '" + joints_[static_cast<size_t>(pj)] + "'");
  tracker_->setPersonPhase(pf.series.w, pf.series.fundamentalPhase());
  ref_range_ = ref_.col(range_joint_).maxCoeff() - ref_.col(range_joint_).minCoeff();
  // the class average: the generated normal-speed subjects against this first
  // reference (what "a normal cost" is for the robot as it starts)
  class_average_ = config_.class_average;
  if (!(class_average_ > 0) && J == 4) {
    Eigen::MatrixXd tiled(3 * ref_.rows(), J);
    for (int c = 0; c < 3; ++c) tiled.middleRows(c * ref_.rows(), ref_.rows()) = ref_;
    double sum = 0.0;
    try {
      for (const FistBumpSubject& s : FistBumpSubjects()) {
        const JointRecording r = GenerateFistBump(s, FistBumpSpeed::kNormal, 1.0, 1.0, kFistBumpSamples);
        sum += MultiJointSodtw(tiled, r.angles, kappa_, r.source).cost;
      }
      class_average_ = sum / kFistBumpSubjects;
    } catch (const UserError&) {
      class_average_ = 0.0;  // a reference with nothing periodic (an untrained model): the ideal one's below
    }
  }
  if (!(class_average_ > 0)) class_average_ = FistBumpTableTwo()[1].mean;
  amp_total_ = freq_total_ = 1.0;
  segments_.clear();
  sample_ = -1;
  samples_ = person_i_ = since_step_ = 0;
  finished_ = false;
  have_pending_ = false;
  target_ = q_now;
  zero_qd_ = Eigen::VectorXd::Zero(q_now.size());
  command_ = ref_.row(0).transpose();
  actual_ = command_;
  for (int j = 0; j < J; ++j) target_[dofs_[static_cast<size_t>(j)]] = command_[j];
  sim.setJointPositions(robot_, target_);
}

void AmiMultiJointTask::declareStreams(SimRecorder& recorder) {
  recorder_ = &recorder;
  std::vector<std::string> names, units;
  for (const std::string& j : joints_) names.push_back("command_" + j), units.push_back("rad");
  for (const std::string& j : joints_) names.push_back("actual_" + j), units.push_back("rad");
  for (const char* n : {"open_cost", "amplitude_total", "frequency_total"}) names.push_back(n), units.push_back("-");
  const size_t J = joints_.size();
  recorder.addStream("ami_multijoint", StreamKind::kCustom, names, units, [this, J](const Simulation&, double* row) {
    for (size_t j = 0; j < J; ++j) row[j] = command_[static_cast<Eigen::Index>(j)];
    for (size_t j = 0; j < J; ++j) row[J + j] = actual_[static_cast<Eigen::Index>(j)];
    row[2 * J] = openCost();
    row[2 * J + 1] = amp_total_;
    row[2 * J + 2] = freq_total_;
  });
  segments_stream_ = recorder.addEventStream(
      "ami_segments", StreamKind::kReward,
      {"t", "start", "length", "cost", "fuzzy_cost", "range_ratio", "amplitude", "frequency", "amplitude_total",
       "frequency_total", "stepped"},
      {"s", "-", "-", "rad", "-", "-", "-", "-", "-", "-", "-"});
  references_stream_ = recorder.addEventStream("ami_references", StreamKind::kCustom,
                                               {"t", "reference", "cycle_samples", "amplitude_total", "frequency_total"},
                                               {"s", "-", "-", "-", "-"});
}

double AmiMultiJointTask::openCost() const { return tracker_ ? tracker_->open().cost : 0.0; }

void AmiMultiJointTask::closeSegment(double t) {
  const SodtwSegment& seg = tracker_->lastClosed();
  AmiSegmentStep s;
  s.t = t;
  s.start = seg.start;
  s.length = seg.length;
  s.cost = seg.cost;
  const double scale = fuzzy_.inputs()[0].scale;
  s.fuzzy_cost = seg.cost * scale / class_average_;
  const Eigen::VectorXd pc = person_.col(range_joint_).segment(seg.start, seg.length);
  s.range_ratio = ref_range_ > 0 ? (pc.maxCoeff() - pc.minCoeff()) / ref_range_ : 1.0;
  // the rules read crisp values; a fuzzy cost is the cost in the rules' units
  const double in[2] = {s.fuzzy_cost, s.range_ratio};
  std::vector<double> out(fuzzy_.outputs().size());
  fuzzy_.infer(in, out.data());
  const double a = out[static_cast<size_t>(fuzzy_.output("amplitude"))];
  const double f = out[static_cast<size_t>(fuzzy_.output("frequency"))];
  if (++since_step_ >= config_.patience) {
    since_step_ = 0;
    s.amplitude = a;
    s.frequency = f;
    const double na = std::clamp(amp_total_ * a, config_.amplitude_min, config_.amplitude_max);
    const double nf = std::clamp(freq_total_ * f, config_.frequency_min, config_.frequency_max);
    s.stepped = std::abs(na - amp_total_) > 1e-4 || std::abs(nf - freq_total_) > 1e-4;
    if (s.stepped) {
      amp_total_ = na;
      freq_total_ = nf;
      inputs_ = ApplyFactorsToFeatures(inputs0_, static_cast<int>(joints_.size()), amp_total_, freq_total_);
      pending_ref_ = makeReference(inputs_);
      have_pending_ = true;
      FourierSeries fs;
      FitHarmonicsAt(pending_ref_.col(gru_->phaseJoint()), kTwoPi / static_cast<double>(pending_ref_.rows()), 3, fs);
      tracker_->setReference(pending_ref_, fs.fundamentalPhase());
    }
  }
  s.amplitude_total = amp_total_;
  s.frequency_total = freq_total_;
  segments_.push_back(s);
  if (recorder_) {
    const double row[11] = {t, double(s.start), double(s.length), s.cost, s.fuzzy_cost, s.range_ratio,
                            s.amplitude, s.frequency, s.amplitude_total, s.frequency_total, s.stepped ? 1.0 : 0.0};
    recorder_->append(segments_stream_, row);
  }
}

void AmiMultiJointTask::control(Simulation& sim, double t) {
  if (orphaned_) return;
  const long k = long(std::floor(t / kSample + 1e-9));
  if (k != sample_ && !finished_) {
    sample_ = k;
    const double ts = double(k) * kSample;
    // the person's sample of this instant
    if (person_i_ < person_.rows()) {
      const Eigen::VectorXd y = person_.row(person_i_).transpose();
      ++person_i_;
      if (tracker_->push(y)) closeSegment(ts);
    } else {
      finished_ = true;
    }
    // the robot's: a new reference starts at the end of the cycle being played
    if (k > 0 && ++ref_index_ >= ref_.rows()) {
      ref_index_ = 0;
      if (have_pending_) {
        prev_ref_ = ref_;
        ref_ = pending_ref_;
        have_pending_ = false;
        ++references_;
        ref_range_ = ref_.col(range_joint_).maxCoeff() - ref_.col(range_joint_).minCoeff();
        if (recorder_) {
          const double row[5] = {ts, double(references_), double(ref_.rows()), amp_total_, freq_total_};
          recorder_->append(references_stream_, row);
          recorder_->mark("reference " + std::to_string(references_) + ": amplitude x" + Fmt("%.3f", amp_total_) +
                          ", frequency x" + Fmt("%.3f", freq_total_) + ", " + std::to_string(ref_.rows()) +
                          " samples a cycle");
        }
      }
    }
    command_ = ref_.row(ref_index_).transpose();
    for (size_t j = 0; j < dofs_.size(); ++j) target_[dofs_[j]] = command_[static_cast<Eigen::Index>(j)];
    ++samples_;
  }
  sim.world().setJointTargets(world_index_, target_, zero_qd_);
}

void AmiMultiJointTask::observe(const Simulation& sim) {
  if (orphaned_) return;
  const Eigen::VectorXd q = sim.world().q(world_index_);
  for (size_t j = 0; j < dofs_.size(); ++j) {
    actual_[static_cast<Eigen::Index>(j)] = q[dofs_[j]];
    const double e = command_[static_cast<Eigen::Index>(j)] - q[dofs_[j]];
    err_sq_ += e * e;
  }
  ++err_n_;
}

void AmiMultiJointTask::orphan() {
  orphaned_ = true;
  recorder_ = nullptr;
}

std::string AmiMultiJointTask::summaryJson() const {
  nlohmann::json segs = nlohmann::json::array();
  for (const AmiSegmentStep& s : segments_)
    segs.push_back({{"t", s.t}, {"start", s.start}, {"length", s.length}, {"cost", s.cost}, {"fuzzy_cost", s.fuzzy_cost},
                    {"range_ratio", s.range_ratio}, {"amplitude", s.amplitude}, {"frequency", s.frequency},
                    {"amplitude_total", s.amplitude_total}, {"frequency_total", s.frequency_total}, {"stepped", s.stepped}});
  nlohmann::json k;
  for (size_t j = 0; j < joints_.size(); ++j) k[joints_[j]] = kappa_.size() ? kappa_[static_cast<Eigen::Index>(j)] : 0.0;
  nlohmann::json j;
  j["segments"] = segs;
  j["references"] = references_;
  j["final"] = {{"amplitude", amp_total_}, {"frequency", freq_total_}};
  j["class_average"] = class_average_;
  j["weights"] = k;
  j["rms_tracking_error_rad"] = err_n_ ? std::sqrt(err_sq_ / double(err_n_ * std::max<size_t>(1, dofs_.size()))) : 0.0;
  j["samples"] = samples_;
  j["reference_cycle_samples"] = ref_.rows();
  return j.dump();
}

// ---- the driver ----------------------------------------------------------------------

std::unique_ptr<Task> MakeAmiMultiJointDriver(const ScriptBlock& b) {
  AmiMultiJointConfig c;
  const auto place = [&b](const std::string& key) { return b.place(key); };
  // a stem, not a file: resolved as path() does, checked for its .generator.json
  c.model = b.string("model");
  if (fs::path(c.model).is_relative()) c.model = (fs::path(b.file()).parent_path() / c.model).lexically_normal().string();
  if (!IsFile(c.model + ".generator.json"))
    ThrowUserError(b.file(), b.place("model"), "no GRU model '" + c.model + "' (" + c.model +
                                                   ".generator.json not found; make one with ami gru train)");
  c.person_path = b.path("person");
  c.default_path = b.has("default") ? b.path("default") : "";
  c.rules_path = b.has("rules") ? b.path("rules") : "";
  c.class_average = b.number("class_average", 0.0);
  const double patience = b.number("patience", 1.0);
  if (patience != std::floor(patience) || patience < 1 || patience > 1000)
    ThrowUserError(b.file(), b.place("patience"), "must be a whole number from 1 to 1000");
  c.patience = int(patience);
  c.amplitude_min = b.number("amplitude_min", c.amplitude_min);
  c.amplitude_max = b.number("amplitude_max", c.amplitude_max);
  c.frequency_min = b.number("frequency_min", c.frequency_min);
  c.frequency_max = b.number("frequency_max", c.frequency_max);
  c.person_arm = b.string("person_arm", "");
  c.skeleton_trim_s = b.number("skeleton_trim_s", 0.0);
  ValidateAmiMultiJointConfig(c, b.file(), place);
  return std::make_unique<AmiMultiJointTask>(std::move(c), b.file());
}

void RegisterAmiMultiJointDriver() { RegisterReplayDriver("ami_multijoint", MakeAmiMultiJointDriver); }

ReplayScript AmiMultiJointRunScript(const AmiMultiJointRunOptions& o) {
  RegisterAmiMultiJointDriver();
  ValidateAmiMultiJointConfig(o, "teachbench ami multijoint", [](const std::string& key) {
    static const std::map<std::string, std::string> options = {
        {"model", "--model"}, {"person", "--person"}, {"class_average", "--class-average"}, {"patience", "--patience"},
        {"amplitude_min", "--amplitude-range"}, {"frequency_min", "--frequency-range"}, {"person_arm", "--person-arm"},
        {"skeleton_trim_s", "--skeleton-trim"}};
    const auto it = options.find(key);
    return it != options.end() ? it->second : key;
  });
  if (!(o.seconds >= 0) || o.seconds > 1e5) ThrowUserError("--seconds", "", "must be in [0, 100000] s (0: the person's length)");
  const std::string scene_path = ResolveScenePath(o.scene);
  if (!IsFile(scene_path))
    ThrowUserError(scene_path, "", "scene file not found (give a path or a bundled scene name)");
  // built in code, the task once: its inputs (bad files fail here) are read for the run
  const AmiMultiJointConfig& config = o;
  auto task = std::make_unique<AmiMultiJointTask>(config);
  ReplayScript s;
  s.file = "ami_multijoint";
  s.name = "ami_multijoint";
  s.scene_path = fs::absolute(scene_path).lexically_normal().string();
  s.timestep = 0.001;
  s.duration_s = o.seconds > 0 ? o.seconds : task->duration() + 0.1;
  s.driver_type = "ami_multijoint";
  s.driver_json = AmiMultiJointDriverJson(config);  // what meta.json records
  s.record = AmiRecordCategories();
  s.record_every_steps = kAmiRecordEverySteps;
  s.build = [config] { return std::make_unique<AmiMultiJointTask>(config); };
  s.setTask(std::move(task));
  return s;
}

AmiMultiJointRunResult RunAmiMultiJoint(const AmiMultiJointRunOptions& o) {
  const ReplayScript script = AmiMultiJointRunScript(o);
  ReplayRunOptions ro;
  ro.overwrite = o.overwrite_recording;
  ro.sync_to_disk = true;
  ro.origin = "ami multijoint";
  const ReplayResult r = RunScript(script, o.recording_dir, ro);
  return {r.driver_summary, r.status, r.dir};
}

}  // namespace tb
