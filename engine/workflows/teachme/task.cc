#include "engine/workflows/teachme/task.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- config --------------------------------------------------------------------

std::vector<SkeletonMotion> TeachMeMotions(const std::string& m) {
  if (m == "both") return {SkeletonMotion::kWaving, SkeletonMotion::kSaluting};
  if (m == "waving") return {SkeletonMotion::kWaving};
  if (m == "saluting") return {SkeletonMotion::kSaluting};
  return {};
}

void ValidateTeachMeTeachConfig(const TeachMeTeachConfig& c, const std::string& file,
                                const std::function<std::string(const std::string&)>& place) {
  if (c.models_dir.empty()) ThrowUserError(file, place("models"), "missing: name a model folder (teachme pretrain)");
  if (c.teacher != "generated")
    ThrowUserError(file, place("teacher"),
                   "expected \"generated\" (the scripted teacher over generated frames), got '" + c.teacher + "'");
  if (c.frames < 1 || c.frames > 1000000) ThrowUserError(file, place("frames"), "must be a whole number from 1 to 1000000");
  if (c.update_every < 1 || c.update_every > 100000)
    ThrowUserError(file, place("update_every"), "must be a whole number from 1 to 100000 (the paper: 64)");
  if (c.eval_frames < 0 || c.eval_frames > 100000)
    ThrowUserError(file, place("eval_frames"), "must be a whole number of frames per class from 0 to 100000");
  if (TeachMeMotions(c.motions).empty())
    ThrowUserError(file, place("motions"), "expected both, waving or saluting, got '" + c.motions + "'");
  if (c.actions_per_frame < 1 || c.actions_per_frame > 1024)
    ThrowUserError(file, place("actions_per_frame"), "must be a whole number from 1 to 1024");
  if (!(c.frame_period_s >= 0.002) || !(c.frame_period_s <= 60.0))
    ThrowUserError(file, place("frame_period_s"), "must be in [0.002, 60] s of simulated time per frame");
}

std::string TeachMeTeachDriverJson(const TeachMeTeachConfig& c) {
  auto abs = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
  json j;
  j["type"] = "teachme_teach";
  j["models"] = abs(c.models_dir);
  j["teacher"] = c.teacher;
  j["frames"] = c.frames;
  j["update_every"] = c.update_every;
  j["eval_frames"] = c.eval_frames;
  j["motions"] = c.motions;
  j["actions_per_frame"] = c.actions_per_frame;
  j["seed"] = c.seed;
  j["frame_period_s"] = c.frame_period_s;
  if (!c.policy_script.empty()) j["policy_script"] = abs(c.policy_script);
  if (!c.models_out.empty()) j["models_out"] = abs(c.models_out);
  if (c.overwrite) j["overwrite"] = true;
  return j.dump();
}

TeachMeTeachSetup MakeTeachMeTeachSetup(const TeachMeTeachConfig& c) {
  TeachMeTeachSetup s;
  s.models = std::make_unique<TeachMeModels>(LoadTeachMeModels(c.models_dir));
  if (!c.policy_script.empty()) ImportPolicyScript(*s.models, c.policy_script);
  s.nao = std::make_unique<RobotModel>(LoadUrdf(NaoUrdfPath()));
  s.frames = std::make_shared<const SkeletonFrameSet>(MakeTeachingFrames(*s.nao, c.frames, c.seed, TeachMeMotions(c.motions)));
  if (c.eval_frames > 0) {
    auto set = std::make_shared<const SkeletonFrameSet>(MakeEvaluationSet(*s.nao, c.eval_frames, c.seed));
    s.evaluator = std::make_shared<const TeachMeEvaluator>(*s.nao, set, s.models->skeleton_vae);
  }
  s.session.update_every = c.update_every;
  s.session.phase3.actions_per_frame = c.actions_per_frame;
  s.session.seed = c.seed;
  s.session.source = "scripted teacher: " + std::to_string(c.frames) + " generated frames (" + c.motions +
                     ", subjects " + std::to_string(TeachMeSubjects::kTeachFirst) + "-" +
                     std::to_string(TeachMeSubjects::kTeachFirst + TeachMeSubjects::kTeachCount - 1) + ", seed " +
                     std::to_string(c.seed) + ")";
  return s;
}

TeachMeTeachResult RunTeachMeTeachDirect(TeachMeTeachSetup& s, bool async,
                                         const std::function<void(const TeachUpdateRow&)>& on_update) {
  TeachSessionOptions o = s.session;
  o.async = async;
  TeachingSession session(*s.models, o, s.evaluator);
  size_t reported = 0;
  auto report = [&] {
    for (; reported < session.updates().size(); ++reported)
      if (on_update) on_update(session.updates()[reported]);
  };
  report();
  for (int i = 0; i < s.frames->rows(); ++i) {
    session.poll();
    report();
    const Eigen::VectorXd z = session.latent(s.frames->calibrated[size_t(i)]);
    session.confirm(z, s.frames->teacher.row(i).transpose());
  }
  session.flush();
  report();
  TeachMeTeachResult r;
  r.updates = session.updates();
  r.models = std::make_unique<TeachMeModels>(session.result());
  return r;
}

// ---- the task --------------------------------------------------------------------

std::vector<std::string> TeachMeStreamColumns() {
  return {"t", "frame", "taught", "L_p2", "L_p3", "teacher_error_rad", "wrist_yaw_error_rad", "policy"};
}
std::vector<std::string> TeachMeStreamUnits() { return {"s", "", "", "", "", "rad", "rad", ""}; }

TeachMeTask::TeachMeTask(TeachMeTeachConfig config, std::string source)
    : config_(std::move(config)), source_(std::move(source)) {
  // read now so a bad folder fails when the script is loaded, before any run;
  // the frames and the evaluation set are made on attach
  TeachMeModels models = LoadTeachMeModels(config_.models_dir);
  if (!config_.policy_script.empty()) ImportPolicyScript(models, config_.policy_script);
}

TeachMeTask::~TeachMeTask() = default;

double TeachMeTask::duration() const { return config_.frames * config_.frame_period_s; }

void TeachMeTask::attach(Simulation& sim) {
  const SceneDesc& desc = sim.scene().desc();
  const std::string file = source_.empty() ? desc.source_path : source_;
  int robot = -1;
  if (!desc.workflow.robot.empty()) {
    robot = sim.findRobot(desc.workflow.robot);
    if (robot < 0) ThrowUserError(desc.source_path, "workflow.robot", "no robot '" + desc.workflow.robot + "' in the scene");
  } else {
    for (int i = 0; i < sim.numRobots() && robot < 0; ++i)
      if (sim.robot(i).model.jointIndex(kNaoArmJointNames[0]) >= 0) robot = i;
  }
  if (robot < 0)
    ThrowUserError(file, "scene", "the TeachMe task needs a NAO (a robot with the 10 arm joints), e.g. nao_teaching");
  const SimRobot& r = sim.robot(robot);
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    const int joint = r.model.jointIndex(kNaoArmJointNames[size_t(j)]);
    if (joint < 0 || r.model.joints[size_t(joint)].dof < 0)
      ThrowUserError(desc.source_path, "robots." + r.desc.name,
                     std::string("the robot has no joint ") + kNaoArmJointNames[size_t(j)] + " (TeachMe needs a NAO)");
    dofs_[size_t(j)] = r.model.joints[size_t(joint)].dof;
  }
  world_robot_ = r.world_index;
  setup_ = MakeTeachMeTeachSetup(config_);
  targets_ = sim.world().jointTargets(world_robot_);
  target_rates_ = Eigen::VectorXd::Zero(targets_.size());
  reward_ = std::make_unique<Lp2Reward>(*setup_.nao);
  session_ = std::make_unique<TeachingSession>(*setup_.models, setup_.session, setup_.evaluator);
  shown_ = -1;
  finished_ = false;
}

void TeachMeTask::declareStreams(SimRecorder& recorder) {
  recorder_ = &recorder;
  stream_ = recorder.addEventStream("teachme", StreamKind::kCustom, TeachMeStreamColumns(), TeachMeStreamUnits());
}

void TeachMeTask::showFrame(Simulation& sim, int i) {
  // an update started during an earlier frame is swapped in now (waiting if needed)
  if (session_->updating() && update_started_at_ < i) {
    session_->wait();
    ++policy_version_;
    if (recorder_) recorder_->mark("policy update " + std::to_string(policy_version_) + " applied (" +
                                   std::to_string(session_->updates().back().taught) + " frames taught)");
  }
  const SkeletonFrameSet& f = *setup_.frames;
  z_shown_ = session_->latent(f.calibrated[size_t(i)]);
  const Eigen::VectorXd q = session_->predict(z_shown_);
  const Eigen::VectorXd gt = f.teacher.row(i).transpose();
  const Lp2Result lp2 = reward_->evaluate(f.calibrated[size_t(i)], q);
  const NaoArmKinematics& nao = reward_->kinematics();
  double err = 0.0;
  for (int j = 0; j < kNaoArmJointCount; ++j) err += std::abs(std::clamp(q[j], nao.lower()[j], nao.upper()[j]) - gt[j]);
  const double wrist = 0.5 * (std::abs(std::clamp(q[kLWristYaw], nao.lower()[kLWristYaw], nao.upper()[kLWristYaw]) - gt[kLWristYaw]) +
                              std::abs(std::clamp(q[kRWristYaw], nao.lower()[kRWristYaw], nao.upper()[kRWristYaw]) - gt[kRWristYaw]));
  if (recorder_) {
    const double row[kTeachMeStreamColumns] = {sim.world().time(), double(i), double(session_->taught()), lp2.L_p2,
                                               RewardLp3(q, gt), err / kNaoArmJointCount, wrist, double(policy_version_)};
    recorder_->append(stream_, row);
  }
  // the teacher's answer: the robot's targets move there from the last answer
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    from_[j] = shown_ < 0 ? sim.world().q(world_robot_)[dofs_[size_t(j)]] : to_[j];
    to_[j] = gt[j];
  }
  frame_start_ = double(i) * config_.frame_period_s;
  shown_ = i;
}

void TeachMeTask::end() {
  session_->flush();
  policy_version_ = int(session_->updates().size()) - 1;
  if (recorder_) recorder_->mark("teaching done: " + std::to_string(session_->taught()) + " frames, " +
                                 std::to_string(policy_version_) + " updates");
  if (!config_.models_out.empty()) SaveTeachMeModels(session_->result(), config_.models_out, config_.overwrite);
  finished_ = true;
}

void TeachMeTask::control(Simulation& sim, double t) {
  if (finished_) return;
  const int frame = int(std::floor(t / config_.frame_period_s + 1e-9));
  if (frame != shown_) {
    // the frame on show ends: the teacher confirms it
    if (shown_ >= 0) {
      if (session_->confirm(z_shown_, setup_.frames->teacher.row(shown_).transpose())) {
        update_started_at_ = shown_;
        if (recorder_)
          recorder_->mark("policy update started (" + std::to_string(session_->taught()) + " frames taught)");
      }
    }
    if (frame >= config_.frames) {
      end();
      return;
    }
    showFrame(sim, frame);
  }
  // smoothstep from the last pose to this frame's over 60 % of the frame, rates fed forward
  const double move_s = 0.6 * config_.frame_period_s;
  const double a = std::clamp((t - frame_start_) / move_s, 0.0, 1.0);
  const double s = a * a * (3.0 - 2.0 * a), ds = 6.0 * a * (1.0 - a) / move_s;
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    const int d = dofs_[size_t(j)];
    targets_[d] = from_[j] + s * (to_[j] - from_[j]);
    target_rates_[d] = ds * (to_[j] - from_[j]);
  }
  sim.world().setJointTargets(world_robot_, targets_, target_rates_);
}

std::string TeachMeTask::summaryJson() const {
  if (!session_) return {};
  json j = json::parse(TeachUpdatesToJson(session_->updates()));
  j["frames"] = session_->taught();
  j["update_every"] = config_.update_every;
  j["actions_per_frame"] = config_.actions_per_frame;
  j["eval_frames_per_class"] = config_.eval_frames;
  if (!config_.models_out.empty() && finished_) j["models_out"] = config_.models_out;
  return j.dump();
}

// ---- the replay-script driver ------------------------------------------------------

std::unique_ptr<Task> MakeTeachMeReplayDriver(const ScriptBlock& b) {
  TeachMeTeachConfig c;
  auto whole = [&b](const char* key, double fallback, double lo, double hi) {
    const double v = b.number(key, fallback);
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      ThrowUserError(b.file(), b.place(key),
                     "must be a whole number from " + std::to_string(long(lo)) + " to " + std::to_string(long(hi)));
    return v;
  };
  auto folder_or_file = [&b](const char* key) {
    const std::string p = b.string(key);
    return (fs::path(p).is_absolute() ? fs::path(p) : fs::path(b.file()).parent_path() / p).lexically_normal().string();
  };
  c.models_dir = folder_or_file("models");
  c.teacher = b.string("teacher", "generated");
  c.frames = int(whole("frames", 1024, 1, 1000000));
  c.update_every = int(whole("update_every", kPhase3Batch, 1, 100000));
  c.eval_frames = int(whole("eval_frames", 5000, 0, 100000));
  c.motions = b.string("motions", "both");
  c.actions_per_frame = int(whole("actions_per_frame", kPhase3ActionsPerFrame, 1, 1024));
  c.seed = std::uint64_t(whole("seed", 1, 0, 9007199254740992.0));
  c.frame_period_s = b.number("frame_period_s", 0.25);
  if (b.has("policy_script")) c.policy_script = b.path("policy_script");
  if (b.has("models_out")) c.models_out = folder_or_file("models_out");
  c.overwrite = b.boolean("overwrite", false);
  ValidateTeachMeTeachConfig(c, b.file(), [&b](const std::string& key) { return b.place(key); });
  if (!IsFolder(c.models_dir))
    ThrowUserError(b.file(), b.place("models"), "no such model folder: " + c.models_dir + " (paths are relative to the script's folder)");
  if (!c.models_out.empty() && !c.overwrite && Exists(c.models_out))
    ThrowUserError(b.file(), b.place("models_out"), c.models_out + " already exists; set \"overwrite\": true to replace it");
  try {
    return std::make_unique<TeachMeTask>(std::move(c), b.file());
  } catch (const UserError& e) {
    throw UserError(std::string(e.what()) + " (named by " + b.file() + ": driver)");
  }
}

void RegisterTeachMeReplayDriver() { RegisterReplayDriver("teachme_teach", MakeTeachMeReplayDriver); }

ReplayScript TeachMeTeachRunScript(const TeachMeTeachConfig& c, const std::string& scene) {
  RegisterTeachMeReplayDriver();
  ValidateTeachMeTeachConfig(c, "teachbench teachme teach", [](const std::string& key) {
    static const std::map<std::string, std::string> options = {
        {"models", "--models"}, {"teacher", "--teacher"}, {"frames", "--frames"}, {"update_every", "--update-every"},
        {"eval_frames", "--eval-frames"}, {"motions", "--motions"}, {"actions_per_frame", "--actions-per-frame"},
        {"frame_period_s", "--frame-period"}};
    const auto it = options.find(key);
    return it != options.end() ? it->second : key;
  });
  const std::string scene_path = ResolveScenePath(scene);
  if (!IsFile(scene_path))
    ThrowUserError(scene_path, "", "scene file not found (give a path or a bundled scene name)");
  // built in code, the task once: the models are read here, for the run
  auto task = std::make_unique<TeachMeTask>(c, "teachbench teachme teach");
  ReplayScript s;
  s.file = "teachme_teach";
  s.name = "teachme_teach";
  s.scene_path = fs::absolute(scene_path).lexically_normal().string();
  s.timestep = kTeachMeTimestep;
  s.seed = c.seed;
  s.duration_s = task->endsByItself() ? 0.0 : task->duration();
  s.driver_type = "teachme_teach";
  s.driver_json = TeachMeTeachDriverJson(c);  // what meta.json records
  s.record = {"time", "joint_positions", "joint_targets", "markers"};
  s.record_every_steps = kTeachMeRecordEverySteps;
  s.build = [c] { return std::make_unique<TeachMeTask>(c, "teachbench teachme teach"); };
  s.setTask(std::move(task));
  return s;
}

}  // namespace tb
