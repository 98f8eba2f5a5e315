#include "engine/workflows/ami/task.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/ami/adaptation.h"
#include "engine/workflows/ami/arm_retarget.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace fs = std::filesystem;

namespace {

constexpr double kSample = kAmiSamplePeriod;  // s between commands (Taghavi et al., n.d.)

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

// ---- config --------------------------------------------------------------------

void ValidateAmiReplayConfig(const AmiReplayConfig& c, const ConfigSource& source) {
  const std::string& file = source.file;
  const auto place = [&source](const std::string& key) { return source.at(key); };
  if (c.method != "ddpg" && c.method != "fast")
    ThrowUserError(file, place("method"), "expected ddpg or fast, got '" + c.method + "'");
  if (c.method == "ddpg" && !TorchAvailable())
    ThrowUserError(file, place("method"), "ddpg needs libtorch, which this teachbench was built without; use fast");
  if (!std::isfinite(c.r_m)) ThrowUserError(file, place("r_m"), "must be a finite episodic reward (rad), e.g. -35");
  if (!(c.episodes_per_second > 0) || c.episodes_per_second > 1000)
    ThrowUserError(file, place("episodes_per_second"), "must be in (0, 1000] learner episodes per simulated second");
  if (c.window_samples < 0 || c.window_samples > 100000)
    ThrowUserError(file, place("window_samples"), "must be a whole number of samples >= 0 (0: one default cycle)");
  if (!(c.blend_s >= 0) || c.blend_s > 10) ThrowUserError(file, place("blend_s"), "must be in [0, 10] s");
  if (c.harmonics < 0 || c.harmonics > 50)
    ThrowUserError(file, place("harmonics"), "must be a whole number from 0 (chosen) to 50");
  if (!c.person_arm.empty() && c.person_arm != "right" && c.person_arm != "left")
    ThrowUserError(file, place("person_arm"), "expected right or left, got '" + c.person_arm + "'");
  if (!(c.skeleton_trim_s >= 0) || c.skeleton_trim_s > 1e4)
    ThrowUserError(file, place("skeleton_trim_s"), "must be a number of seconds >= 0");
  if (!std::isfinite(c.range.alpha_min) || !std::isfinite(c.range.alpha_max) || c.range.alpha_min < 0 ||
      c.range.alpha_min > c.range.alpha_max)
    ThrowUserError(file, place("alpha_min"), "need 0 <= alpha_min <= alpha_max, finite");
  if (!std::isfinite(c.range.w_min) || !std::isfinite(c.range.w_max) || !(c.range.w_min > 0) ||
      c.range.w_min > c.range.w_max || c.range.w_max >= M_PI)
    ThrowUserError(file, place("w_min"), "need 0 < w_min <= w_max < pi rad/sample");
}

std::string AmiReplayDriverJson(const AmiReplayConfig& c) {
  auto abs = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
  nlohmann::json j;
  j["type"] = "ami_replay";
  j["default"] = abs(c.default_path);
  j["person"] = abs(c.person_path);
  if (!c.joint.empty()) j["joint"] = c.joint;
  j["method"] = c.method;
  j["r_m"] = c.r_m;
  j["episodes_per_second"] = c.episodes_per_second;
  j["window_samples"] = c.window_samples;
  j["blend_s"] = c.blend_s;
  j["seed"] = c.seed;
  j["harmonics"] = c.harmonics;
  if (!c.person_arm.empty()) j["person_arm"] = c.person_arm;
  if (c.skeleton_trim_s > 0) j["skeleton_trim_s"] = c.skeleton_trim_s;
  j["alpha_min"] = c.range.alpha_min;
  j["alpha_max"] = c.range.alpha_max;
  j["w_min"] = c.range.w_min;
  j["w_max"] = c.range.w_max;
  return j.dump();
}

// ---- the task --------------------------------------------------------------------

// The inputs as loaded (skeleton clips retargeted on attach, when the robot
// is known), and what attach() derives from them.
struct AmiReplayTask::Inputs {
  std::optional<DefaultMotion> default_motion;
  std::optional<JointRecording> person;
  std::optional<SkeletonClip> default_clip, person_clip;
  AdaptationInput adaptation;
  FourierSeries series;  // the driven joint's default
  std::unique_ptr<FactorRollout> rollout;  // alpha bounds within the limits
  struct Other {
    int dof = -1;
    FourierSeries series;
    double ratio = 1.0;  // its fundamental over the driven joint's
    bool hold = false;   // no periodic fit: hold `value`
    double value = 0.0;
  };
  std::vector<Other> others;
  int window = 0;  // fast: samples per episode
};

AmiReplayTask::AmiReplayTask(AmiReplayConfig config, ConfigSource source)
    : config_(std::move(config)), source_(std::move(source)), in_(std::make_unique<Inputs>()) {
  ValidateAmiReplayConfig(config_, source_);
  r_m_ = config_.r_m;
  if (config_.loaded) {  // loaded (and adapted) by the caller: nothing to read
    in_->default_motion = config_.loaded->default_motion;
    in_->person = config_.loaded->person;
    return;
  }
  // read now, once, so a bad file fails when the script is loaded
  auto named = [this](const std::string& key, const auto& load) {
    try {
      load();
    } catch (const UserError& e) {
      throw UserError(std::string(e.what()) + " (named by " + source_.file + ": " + source_.at(key) + ")");
    }
  };
  named("default", [&] {
    if (IsSkeletonPath(config_.default_path)) in_->default_clip = LoadSkeletonClip(config_.default_path);
    else in_->default_motion = LoadDefaultMotion(config_.default_path);
  });
  named("person", [&] {
    if (IsSkeletonPath(config_.person_path)) in_->person_clip = LoadSkeletonClip(config_.person_path);
    else in_->person = LoadJointRecording(config_.person_path);
  });
}

AmiReplayTask::~AmiReplayTask() { stopLearner(); }

void AmiReplayTask::stopLearner() {
  stop_ = true;
  if (worker_.joinable()) worker_.join();
}

void AmiReplayTask::attach(Simulation& sim) {
  const SceneDesc& desc = sim.scene().desc();
  const std::string scene = desc.source_path.empty() ? std::string("scene") : desc.source_path;
  robot_ = FindAmiRobot(sim, "the AMI replay");
  const SimRobot& robot = sim.robot(robot_);
  world_index_ = robot.world_index;
  const RobotModel& model = robot.model;
  const Eigen::VectorXd q_now = sim.world().q(world_index_);

  // skeleton clips become joint angles of this robot
  if (in_->default_clip || in_->person_clip) {
    const RetargetRobot rr = MakeRetargetRobot(model, desc.workflow.arm_links, q_now, scene);
    ArmRetargetOptions ro;
    ro.side = config_.person_arm;
    ro.trim_s = config_.skeleton_trim_s;
    if (in_->default_clip) {
      in_->default_motion = DefaultMotion{};
      in_->default_motion->samples = RetargetSkeleton(*in_->default_clip, model, rr.arm, rr.q0, ro, config_.default_path);
    }
    if (in_->person_clip) in_->person = RetargetSkeleton(*in_->person_clip, model, rr.arm, rr.q0, ro, config_.person_path);
  }
  // a CSV's joint columns: all joints of this robot, or (another robot's
  // recording, played on the workflow joint) none; a misspelt one is named
  for (const JointRecording* r : {&in_->default_motion->samples, &*in_->person})
    if (fs::path(r->source).extension() == ".csv" && IsFile(r->source))
      MatchJointColumns(model, robot.desc.name, r->joints, r->source, 1, 2);
  // the column: asked for, else the scene's joint when the person has it, else the widest
  std::string column = config_.joint;
  if (column.empty() && !desc.workflow.joint.empty() && in_->person->column(desc.workflow.joint) >= 0)
    column = desc.workflow.joint;
  // the caller's adaptation when it is the one for this column; else made here
  const AdaptationInput* given = config_.loaded ? config_.loaded->adaptation.get() : nullptr;
  in_->adaptation = given && (column.empty() || given->joint == column)
                        ? *given
                        : PrepareAdaptation(*in_->default_motion, *in_->person, column, config_.harmonics);
  const AdaptationInput& a = in_->adaptation;
  joint_ = a.joint;
  in_->series = a.default_series;
  // the robot's joint: the column's name, else the scene's workflow joint
  auto dofOf = [&](const std::string& name) {
    const int j = model.jointIndex(name);
    return j >= 0 ? model.joints[size_t(j)].dof : -1;
  };
  robot_joint_ = dofOf(joint_) >= 0 ? joint_ : desc.workflow.joint;
  dof_ = robot_joint_.empty() ? -1 : dofOf(robot_joint_);
  if (dof_ < 0) {
    std::string names;
    for (int d = 0; d < model.numDofs(); ++d) names += (d ? ", " : "") + model.dofJoint(d).name;
    ThrowUserError(scene, "workflow.joint",
                   "'" + joint_ + "' is not a joint of '" + robot.desc.name + "'; name the robot joint that plays it ("
                       + names + ")");
  }
  const Joint& jd = model.dofJoint(dof_);
  range_ = config_.range;
  range_.sample_period_s = kSample;
  if (std::isfinite(jd.lower) && std::isfinite(jd.upper)) {
    range_.position_lower = jd.lower;
    range_.position_upper = jd.upper;
  }
  if (jd.velocity > 0) range_.velocity_limit_rad_s = jd.velocity;
  in_->rollout = std::make_unique<FactorRollout>(in_->series, range_);
  default_factors_ = {in_->rollout->boundAlpha(1.0, in_->series.w), in_->series.w};
  if (default_factors_.alpha <= 0.0)
    ThrowUserError(config_.default_path, "", "the default motion's mean (" + Fmt("%.3f", in_->series.a0) +
                                                 " rad) is outside " + robot_joint_ + "'s limits");

  // the default's other joints that the robot has: the same phase, shape 1
  const JointRecording& def = in_->default_motion->samples;
  in_->others.clear();
  for (size_t c = 0; c < def.joints.size(); ++c) {
    const int d = dofOf(def.joints[c]);
    if (d < 0 || d == dof_) continue;
    Inputs::Other o;
    o.dof = d;
    o.value = def.angles(0, Eigen::Index(c));
    try {
      if (in_->default_motion->fourier) {
        o.series = in_->default_motion->fourier->joints[c].series;
      } else {
        o.series = FitFourier(def.angles.col(Eigen::Index(c)), {}, def.source).series;
      }
      o.ratio = o.series.w / in_->series.w;
    } catch (const UserError&) {
      o.hold = true;  // constant or not periodic: held where it starts
    }
    in_->others.push_back(o);
  }

  // the learner
  const int n = int(a.person.size());
  if (config_.method == "ddpg") {
    ddpg_ = std::make_unique<DdpgFactorLearner>(in_->series, a.person, range_, DdpgLearnerOptions{}, config_.seed);
  } else {
    fast_ = std::make_unique<FastEstimator>();
    in_->window = config_.window_samples > 0 ? config_.window_samples : in_->series.cycleSamples();
    if (in_->window < 8 || in_->window > n)
      ThrowUserError(config_.person_path, "", "a window of " + std::to_string(in_->window) + " samples against " +
                                                  std::to_string(n) + " in the recording; need 8 to " + std::to_string(n));
  }

  // the first command, where the robot starts (no jump at t = 0)
  alpha_ = default_factors_.alpha;
  w_ = default_factors_.w;
  theta_ = 0.0;
  sample_ = -1;
  samples_ = 0;
  target_ = q_now;
  zero_qd_ = Eigen::VectorXd::Zero(q_now.size());
  command_ = last_command_ = in_->series.a0 + alpha_ * in_->series.bracket(0.0);
  target_[dof_] = command_;
  for (const Inputs::Other& o : in_->others) target_[o.dof] = o.hold ? o.value : o.series.value(0.0);
  sim.setJointPositions(robot_, target_);
  actual_ = command_;
  hist_cmd_.assign(kHistory, 0.0f);
  hist_act_.assign(kHistory, 0.0f);

  if (ddpg_ && config_.background_learner) {
    stop_ = false;
    worker_ = std::thread([this] {
      try {
        while (!stop_) {
          const AmiEpisode e = ddpg_->trainEpisode();
          const Factors f = ddpg_->boundedFactors(e);
          std::lock_guard<std::mutex> lock(queue_mutex_);
          queue_.emplace_back(e, f);
        }
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> lock(queue_mutex_);
        worker_error_ = std::string("DDPG learner: ") + ex.what();
      }
    });
  }
}

void AmiReplayTask::declareStreams(SimRecorder& recorder) {
  recorder_ = &recorder;
  recorder.addStream("ami", StreamKind::kCustom,
                     {"command_rad", "actual_rad", "error_rad", "alpha", "w", "r_m", "phase_rad"},
                     {"rad", "rad", "rad", "-", "rad/sample", "rad", "rad"}, [this](const Simulation&, double* row) {
                       row[0] = command_;
                       row[1] = actual_;
                       row[2] = command_ - actual_;
                       row[3] = alpha_;
                       row[4] = w_;
                       row[5] = r_m_;
                       row[6] = theta_;
                     });
  commands_stream_ = recorder.addEventStream("ami_commands", StreamKind::kCustom, {"t", "sample", "command_rad"},
                                             {"s", "-", "rad"});
  episodes_stream_ = recorder.addEventStream("ami_episodes", StreamKind::kReward,
                                             {"t", "episode", "reward", "alpha_ave", "w_ave", "r_m", "switched"},
                                             {"s", "-", "rad", "-", "rad/sample", "rad", "-"});
  switches_stream_ = recorder.addEventStream("ami_switches", StreamKind::kCustom,
                                             {"t", "episode", "reward", "alpha", "w"},
                                             {"s", "-", "rad", "-", "rad/sample"});
}

void AmiReplayTask::applyEpisode(const AmiEpisode& e, const Factors& f, double t) {
  AmiReplayEpisode r;
  r.t = t;
  r.episode = e.episode;
  r.reward = e.reward;
  r.alpha = f.alpha;
  r.w = f.w;
  r.switched = e.reward > r_m_;
  if (r.switched) {
    // R_m rises to the reward; the motion ramps to the episode's factors from
    // the next sample on, keeping the phase
    r_m_ = e.reward;
    ramp_alpha0_ = alpha_;
    ramp_w0_ = w_;
    ramp_alpha1_ = f.alpha;
    ramp_w1_ = f.w;
    ramp_samples_ = std::max(1, int(std::lround(config_.blend_s / kSample)));
    ramp_left_ = ramp_samples_;
    switches_.push_back({t, e.episode, e.reward, f.alpha, f.w});
    if (recorder_) {
      const double row[5] = {t, double(e.episode), e.reward, f.alpha, f.w};
      recorder_->append(switches_stream_, row);
      recorder_->mark("switch: episode " + std::to_string(e.episode) + " reward " + Fmt("%.3f", e.reward) +
                      " beat R_m; alpha " + Fmt("%.4f", f.alpha) + ", w " + Fmt("%.5f", f.w) + " rad/sample");
    }
  }
  r.r_m = r_m_;
  episodes_.push_back(r);
  if (recorder_) {
    const double row[7] = {t, double(e.episode), e.reward, f.alpha, f.w, r_m_, r.switched ? 1.0 : 0.0};
    recorder_->append(episodes_stream_, row);
  }
}

void AmiReplayTask::runDueEpisodes(double t) {
  if (ddpg_ && config_.background_learner) {
    std::vector<std::pair<AmiEpisode, Factors>> ready;
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      ready.swap(queue_);
    }
    for (const auto& [e, f] : ready) {
      ++episodes_run_;
      applyEpisode(e, f, t);
    }
    return;
  }
  if (ddpg_) {
    // episode k at t = k / rate
    const int due = int(std::floor(t * config_.episodes_per_second + 1e-9));
    while (episodes_run_ < due) {
      const AmiEpisode e = ddpg_->trainEpisode();
      ++episodes_run_;
      applyEpisode(e, ddpg_->boundedFactors(e), t);
    }
    return;
  }
  // fast: a window of W new person samples (sample i arrives at i * 22 ms)
  const Eigen::VectorXd& person = in_->adaptation.person;
  const int n = int(person.size()), W = in_->window;
  const int arrived = std::min(n, int(std::floor(t / kSample + 1e-9)) + 1);
  while ((episodes_run_ + 1) * W <= arrived) {
    const FactorEstimate est = fast_->estimate(in_->series, person.segment(episodes_run_ * W, W), range_);
    ++episodes_run_;
    AmiEpisode e;
    e.episode = episodes_run_;
    e.reward = est.episodic_reward * double(n - 1) / double(W);
    e.alpha_ave = est.alpha;
    e.w_ave = est.w;
    applyEpisode(e, {est.alpha, est.w}, t);
  }
}

void AmiReplayTask::control(Simulation& sim, double t) {
  if (orphaned_) return;
  // sample k covers [k P, (k+1) P); a tiny epsilon keeps k P itself in sample k
  const long k = long(std::floor(t / kSample + 1e-9));
  if (k != sample_) {
    sample_ = k;
    const double ts = double(k) * kSample;
    runDueEpisodes(ts);
    if (k > 0) {
      if (ramp_left_ > 0) {
        const double s = double(ramp_samples_ - ramp_left_ + 1) / ramp_samples_;
        w_ = ramp_w0_ + (ramp_w1_ - ramp_w0_) * s;
        alpha_ = in_->rollout->boundAlpha(ramp_alpha0_ + (ramp_alpha1_ - ramp_alpha0_) * s, w_);
        --ramp_left_;
      }
      theta_ += w_;
    }
    const FourierSeries& s = in_->series;
    command_ = std::clamp(s.a0 + alpha_ * s.bracket(theta_), range_.position_lower, range_.position_upper);
    target_[dof_] = command_;
    for (const Inputs::Other& o : in_->others) target_[o.dof] = o.hold ? o.value : o.series.value(theta_ * o.ratio / s.w);
    if (k > 0) max_step_ = std::max(max_step_, std::abs(command_ - last_command_));
    last_command_ = command_;
    hist_cmd_[size_t(samples_ % kHistory)] = float(command_);
    hist_act_[size_t(samples_ % kHistory)] = float(actual_);
    ++samples_;
    if (recorder_) {
      const double row[3] = {ts, double(k), command_};
      recorder_->append(commands_stream_, row);
    }
  }
  // zero-order hold: the servo keeps the last sample until the next one
  sim.world().setJointTargets(world_index_, target_, zero_qd_);
}

void AmiReplayTask::observe(const Simulation& sim) {
  if (orphaned_) return;
  actual_ = sim.world().q(world_index_)[dof_];
  const double e = command_ - actual_;
  err_sq_ += e * e;
  ++err_n_;
}

void AmiReplayTask::history(std::vector<float>& commanded, std::vector<float>& actual) const {
  const int n = std::min(samples_, kHistory);
  commanded.resize(size_t(n));
  actual.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    const size_t k = size_t((samples_ - n + i) % kHistory);
    commanded[size_t(i)] = hist_cmd_[k];
    actual[size_t(i)] = hist_act_[k];
  }
}

double AmiReplayTask::rmsTrackingError() const { return err_n_ ? std::sqrt(err_sq_ / double(err_n_)) : 0.0; }

std::string AmiReplayTask::failure() const {
  std::lock_guard<std::mutex> lock(const_cast<std::mutex&>(queue_mutex_));
  return worker_error_;
}

void AmiReplayTask::orphan() {
  orphaned_ = true;
  recorder_ = nullptr;
  stopLearner();
}

std::string AmiReplayTask::summaryJson() const {
  nlohmann::json sw = nlohmann::json::array();
  for (const AmiSwitch& s : switches_)
    sw.push_back({{"t", s.t}, {"episode", s.episode}, {"reward", s.reward}, {"alpha", s.alpha}, {"w", s.w}});
  nlohmann::json j;
  j["switches"] = sw;
  j["rms_tracking_error_rad"] = rmsTrackingError();
  j["episodes"] = episodes_run_;
  j["r_m_initial"] = config_.r_m;
  j["r_m"] = r_m_;
  j["method"] = config_.method;
  j["joint"] = joint_;
  j["robot_joint"] = robot_joint_;
  const Factors last = switches_.empty() ? default_factors_ : Factors{switches_.back().alpha, switches_.back().w};
  j["final"] = {{"alpha", last.alpha}, {"w", last.w}};
  j["default"] = {{"alpha", default_factors_.alpha}, {"w", default_factors_.w}};
  j["max_command_step_rad"] = max_step_;
  j["samples"] = samples_;
  return j.dump();
}

// ---- the replay-script driver ------------------------------------------------------

AmiReplayConfig AmiReplayConfigFromJson(const ScriptBlock& b) {
  AmiReplayConfig c;
  auto whole = [&](const char* key, double fallback, double lo, double hi) {
    const double v = b.number(key, fallback);
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      ThrowUserError(b.file(), b.place(key), "must be a whole number from " + Fmt("%.0f", lo) + " to " + Fmt("%.0f", hi));
    return v;
  };
  c.default_path = b.path("default");
  c.person_path = b.path("person");
  c.joint = b.string("joint", "");
  c.method = b.string("method", "ddpg");
  c.r_m = b.number("r_m", c.r_m);
  c.episodes_per_second = b.number("episodes_per_second", c.episodes_per_second);
  c.window_samples = int(whole("window_samples", 0, 0, 100000));
  c.blend_s = b.number("blend_s", c.blend_s);
  c.seed = unsigned(whole("seed", 1, 0, 4294967295.0));
  c.harmonics = int(whole("harmonics", 0, 0, 50));
  c.person_arm = b.string("person_arm", "");
  c.skeleton_trim_s = b.number("skeleton_trim_s", 0.0);
  c.range.alpha_min = b.number("alpha_min", c.range.alpha_min);
  c.range.alpha_max = b.number("alpha_max", c.range.alpha_max);
  c.range.w_min = b.number("w_min", c.range.w_min);
  c.range.w_max = b.number("w_max", c.range.w_max);
  return c;
}

std::unique_ptr<Task> MakeAmiReplayDriver(const ScriptBlock& b) {
  return std::make_unique<AmiReplayTask>(AmiReplayConfigFromJson(b), BlockSource(b));
}

void RegisterAmiReplayDriver() { RegisterReplayDriver("ami_replay", MakeAmiReplayDriver); }

// ---- ami replay ----------------------------------------------------------------------

std::vector<std::string> AmiRecordCategories() {
  return {"time", "joint_positions", "joint_targets", "tracking_error", "markers"};
}

SimRecorderOptions AmiRecorderOptions() {
  SimRecorderOptions o;
  o.categories = AmiRecordCategories();
  o.every_steps = kAmiRecordEverySteps;
  return o;
}

ConfigSource AmiReplaySource() {
  ConfigSource s;
  s.file = "teachbench ami replay";
  s.place = [](const std::string& key) {
    static const std::map<std::string, std::string> options = {
        {"method", "--method"}, {"r_m", "--r-m"},         {"episodes_per_second", "--episodes-per-second"},
        {"window_samples", "--window"}, {"blend_s", "--blend"}, {"harmonics", "--harmonics"},
        {"person_arm", "--person-arm"}, {"skeleton_trim_s", "--skeleton-trim"},
        {"alpha_min", "--alpha-range"}, {"w_min", "--w-range"}, {"default", "--default"}, {"person", "--person"},
        {"seed", "--seed"}, {"joint", "--joint"}};
    const auto it = options.find(key);
    return it != options.end() ? it->second : key;
  };
  return s;
}

ReplayScript AmiReplayRunScript(const AmiReplayRunOptions& o, const ConfigSource& source) {
  if (o.default_path.empty() && !o.loaded)
    ThrowUserError("--default", "", "required: the robot's default motion (CSV, Fourier JSON or .skeleton)");
  if (o.person_path.empty() && !o.loaded) ThrowUserError("--person", "", "required: the person's recording (CSV or .skeleton)");
  if (!(o.seconds > 0) || o.seconds > 1e5) ThrowUserError("--seconds", "", "must be in (0, 100000] s");
  const std::string scene_path = ResolveScenePath(o.scene);
  if (!IsFile(scene_path))
    ThrowUserError(scene_path, "", "scene file not found (give a path or a bundled scene name)");
  const AmiReplayConfig& config = o;
  auto task = std::make_unique<AmiReplayTask>(config, source);  // checked, files read: once
  ReplayScript s;
  s.file = "ami_replay";
  s.name = "ami_replay";
  s.scene_path = fs::absolute(scene_path).lexically_normal().string();
  s.seed = o.seed;
  s.timestep = 0.001;
  s.duration_s = o.seconds;
  s.driver_type = "ami_replay";
  s.driver_json = AmiReplayDriverJson(config);  // what meta.json records
  s.record = AmiRecordCategories();
  s.record_every_steps = kAmiRecordEverySteps;
  s.build = [config, source] { return std::make_unique<AmiReplayTask>(config, source); };
  s.setTask(std::move(task));
  return s;
}

AmiReplayRunResult RunAmiReplay(const AmiReplayRunOptions& o, const ReplayRunOptions& run_options,
                                const ConfigSource& source) {
  const ReplayScript script = AmiReplayRunScript(o, source);
  ReplayRunOptions ro = run_options;
  ro.overwrite = o.overwrite_recording;
  ro.sync_to_disk = true;  // a user's recording: every flush on disk
  ro.origin = "ami replay";
  const ReplayResult r = RunScript(script, o.recording_dir, ro);
  AmiReplayRunResult out;
  out.summary_json = r.driver_summary;
  out.status = r.status;
  out.dir = r.dir;
  out.sim_time_s = r.sim_time_s;
  out.wall_time_s = r.wall_time_s;
  return out;
}

}  // namespace tb
