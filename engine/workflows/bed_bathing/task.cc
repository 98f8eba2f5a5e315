#include "engine/workflows/bed_bathing/task.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/report.h"
#include "engine/workflows/bed_bathing/session.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace fs = std::filesystem;

// ---- config --------------------------------------------------------------------

void ValidateBedBathingConfig(const BedBathingConfig& c, const std::string& file,
                              const std::function<std::string(const std::string&)>& place) {
  if (!c.arm.empty() && c.arm != "straight" && c.arm != "flexed")
    ThrowUserError(file, place("arm"), "expected straight or flexed, got '" + c.arm + "'");
  if (!(c.tau_scale > 0) || c.tau_scale > 100)
    ThrowUserError(file, place("tau"), "must be in (0, 100]: each DMP runs tau x its demonstrated duration");
  if (!(c.force_limit_N > 0) || !std::isfinite(c.force_limit_N))
    ThrowUserError(file, place("force_limit_N"), "must be a positive force (N)");
  const int bases = c.plan.dmp.bases;
  if (bases < 1 || bases > 1000) ThrowUserError(file, place("bases"), "must be a whole number from 1 to 1000");
  if (!(c.plan.dmp.K > 0) || !std::isfinite(c.plan.dmp.K)) ThrowUserError(file, place("K"), "must be a positive spring constant");
  if (!std::isfinite(c.plan.dmp.D)) ThrowUserError(file, place("D"), "must be a finite damping (or left out: 2 sqrt(K))");
  if (!(c.plan.dmp.width_scale > 0) || !std::isfinite(c.plan.dmp.width_scale))
    ThrowUserError(file, place("width"), "must be a positive width scale");
  if (!std::isfinite(c.skin_stiffness_N_m) || c.skin_stiffness_N_m > 1e9)
    ThrowUserError(file, place("skin_stiffness_N_m"), "must be a stiffness in [0, 1e9] N/m (0: rigid)");
  if (!std::isfinite(c.skin_damping_N_s_m) || c.skin_damping_N_s_m > 1e7)
    ThrowUserError(file, place("skin_damping_N_s_m"), "must be a damping in [0, 1e7] N s/m");
}

std::string BedBathingDriverJson(const BedBathingConfig& c) {
  auto abs = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
  nlohmann::json j;
  j["type"] = "dmp_bed_bathing";
  if (!c.session_path.empty()) {
    j["session"] = abs(c.session_path);
  } else {
    j["tau"] = c.tau_scale;
    if (!c.zones_path.empty()) j["zones"] = abs(c.zones_path);
    j["force_limit_N"] = c.force_limit_N;
    j["compliance"] = c.compliance;
    j["approach"] = c.approach;
    j["forcing"] = forcingModeName(c.plan.dmp.forcing);
    j["bases"] = c.plan.dmp.bases;
    j["K"] = c.plan.dmp.K;
    if (c.plan.dmp.D >= 0) j["D"] = c.plan.dmp.D;
    j["width"] = c.plan.dmp.width_scale;
    j["integrator"] = integratorName(c.plan.dmp.integrator);
    j["orientation"] = orientationModeName(c.plan.orientation);
    j["align_demo"] = c.plan.align_demo;
    if (!c.demo_path.empty()) j["demo"] = abs(c.demo_path);
    if (!c.pairs_path.empty()) j["pairs"] = abs(c.pairs_path);
  }
  if (!c.arm.empty()) j["arm"] = c.arm;
  j["physics"] = bedBathingPhysicsName(c.physics);
  if (c.skin_stiffness_N_m >= 0) j["skin_stiffness_N_m"] = c.skin_stiffness_N_m;
  if (c.skin_damping_N_s_m >= 0) j["skin_damping_N_s_m"] = c.skin_damping_N_s_m;
  return j.dump();
}

BedBathingRunSetup PrepareBedBathingRun(const BedBathingConfig& o, const BedBathingSession* session,
                                        const PersonBody& person, bool flexed) {
  const WipePairsFile pairs = LoadWipePairs(o.pairs_path.empty() ? BundledWipePairsPath() : o.pairs_path);
  const WipeDemo demo = session ? LoadSessionDemo(*session)
                                : LoadWipeDemo(o.demo_path.empty() ? BundledWipeDemoPath() : o.demo_path, pairs);
  // a session's pairs; an explicit pairs file's; otherwise the four pairs
  // computed for this person (for the bundled scenes, the bundled file's)
  const std::vector<WipeMotionSpec> motions =
      session ? session->motions
              : !o.pairs_path.empty() ? (flexed ? pairs.flexed : pairs.straight) : MakeWipeMotions(person, flexed);
  BedBathingRunSetup setup;
  BedBathingPlanOptions po = o.plan;
  po.tau_scale = o.tau_scale;
  if (session) {
    setup.settings.zones = session->zones;
    setup.settings.compliance = session->compliance;
    po = session->plan;
  } else {
    setup.settings.zones = o.zones_path.empty() ? std::vector<AvoidZone>{} : LoadAvoidZones(o.zones_path);
    setup.settings.compliance.force_limit_N = o.force_limit_N;
    setup.settings.compliance.retreat = o.compliance;
    setup.settings.compliance.approach = o.compliance && o.approach;
  }
  setup.tau_scale = po.tau_scale;
  setup.plan = MakeBedBathingPlan(demo, motions, po);
  return setup;
}

// ---- the task --------------------------------------------------------------------

struct BedBathingTask::Inputs {
  BedBathingConfig config;
  std::string source;
  std::unique_ptr<BedBathingSession> session;
};

BedBathingTask::BedBathingTask(BedBathingConfig config, std::string source) : inputs_(std::make_unique<Inputs>()) {
  inputs_->config = std::move(config);
  inputs_->source = std::move(source);
  const BedBathingConfig& c = inputs_->config;
  // read now so a bad file fails when the script is loaded, before any run
  if (!c.session_path.empty()) {
    inputs_->session = std::make_unique<BedBathingSession>(LoadBedBathingSession(c.session_path));
    LoadSessionDemo(*inputs_->session);
  } else {
    const WipePairsFile pairs = LoadWipePairs(c.pairs_path.empty() ? BundledWipePairsPath() : c.pairs_path);
    LoadWipeDemo(c.demo_path.empty() ? BundledWipeDemoPath() : c.demo_path, pairs);
    if (!c.zones_path.empty()) LoadAvoidZones(c.zones_path);
  }
  tau_scale_ = inputs_->session ? inputs_->session->plan.tau_scale : c.tau_scale;
  // a session's own mode unless the script or command line asks for the preview
  physics_ = inputs_->session && c.physics == BedBathingPhysics::kFull ? inputs_->session->physics : c.physics;
}

BedBathingTask::BedBathingTask(BedBathingPlan plan, BedBathingSettings settings, BedBathingPhysics physics)
    : plan_(std::make_unique<BedBathingPlan>(std::move(plan))), settings_(std::move(settings)), physics_(physics) {
  if (!plan_->empty() && !(*plan_)[0].segments.empty()) {
    const BedBathingSegment& s = (*plan_)[0].segments[0];
    tau_scale_ = s.dmp.tau() > 0 ? s.tau_s / s.dmp.tau() : 0.0;
  }
}

BedBathingTask::~BedBathingTask() = default;

void BedBathingTask::adjustScene(SceneDesc& desc) const {
  ApplyBedBathingPhysics(physics_, desc);
  if (!inputs_) return;
  const BedBathingConfig& c = inputs_->config;
  if (!c.arm.empty()) desc.person.arm_pose = c.arm;
  if (c.skin_stiffness_N_m >= 0) desc.person.skin_stiffness_N_m = c.skin_stiffness_N_m;
  if (c.skin_damping_N_s_m >= 0) desc.person.skin_damping_N_s_m = c.skin_damping_N_s_m;
  if (desc.person.skin_stiffness_N_m == 0) desc.person.skin_damping_N_s_m = 0;
}

void BedBathingTask::attach(Simulation& sim) {
  const SceneDesc& desc = sim.scene().desc();
  if (!desc.person.present)
    ThrowUserError(inputs_ && !inputs_->source.empty() ? inputs_->source : desc.source_path, "scene",
                   "the bed-bathing task needs a scene with a person (e.g. bed_bathing)");
  if (inputs_) {
    BedBathingRunSetup setup = PrepareBedBathingRun(inputs_->config, inputs_->session.get(), sim.scene().person(),
                                                    desc.person.arm_pose == "flexed");
    tau_scale_ = setup.tau_scale;
    executor_ = std::make_unique<BedBathingExecutor>(sim, std::move(setup.plan), std::move(setup.settings));
  } else {
    executor_ = std::make_unique<BedBathingExecutor>(sim, *plan_, settings_);
  }
}

void BedBathingTask::declareStreams(SimRecorder& recorder) {
  recorder_ = &recorder;
  // the last control sample, held between control steps
  recorder.addStream("bed_bathing", StreamKind::kCustom, BedBathingSampleColumns(), BedBathingSampleUnits(),
                     [this](const Simulation&, double* row) { BedBathingSampleRow(executor_->lastSample(), row); });
  reward_stream_ = recorder.addEventStream("reward", StreamKind::kReward, BedBathingRewardColumns(),
                                           BedBathingRewardUnits());
  executor_->on_reward = [this](const BedBathingTaskStep& ts) {
    double r[kBedBathingRewardColumns];
    BedBathingRewardRow(ts, r);
    recorder_->append(reward_stream_, r);
  };
  executor_->on_event = [this](const BedBathingEvent& e) {
    char text[256];
    BedBathingEventText(e, executor_->plan(), text, sizeof text);
    recorder_->mark(text);
  };
}

void BedBathingTask::control(Simulation&, double) { executor_->preStep(); }
void BedBathingTask::observe(const Simulation&) { executor_->postStep(); }

double BedBathingTask::duration() const { return executor_ ? executor_->plannedDuration() : 0.0; }
bool BedBathingTask::finished() const { return executor_ && executor_->finished(); }
std::string BedBathingTask::failure() const { return executor_ ? executor_->failure() : std::string(); }

std::string BedBathingTask::summaryJson() const {
  if (!executor_) return {};
  nlohmann::json j = nlohmann::json::parse(MotionMetricsToJson(executor_->metrics()));
  j["phase"] = bedBathingPhaseName(executor_->phase());
  j["tau"] = tau_scale_;
  j["physics"] = bedBathingPhysicsName(physics_);
  j["markers_wiped"] = executor_->markers().wiped();
  j["markers_total"] = executor_->markers().size();
  j["cumulative_reward"] = executor_->cumulativeReward();
  j["max_force_between_motions_N"] = executor_->maxForceBetweenMotions();
  return j.dump();
}

// ---- the replay-script driver ------------------------------------------------------

std::unique_ptr<Task> MakeBedBathingReplayDriver(const ScriptBlock& b) {
  BedBathingConfig c;
  const auto place = [&b](const std::string& key) { return b.place(key); };
  if (b.has("session")) c.session_path = b.path("session");
  c.arm = b.string("arm", "");
  c.tau_scale = b.number("tau", 2.0);
  if (b.has("zones")) c.zones_path = b.path("zones");
  c.force_limit_N = b.number("force_limit_N", 10.0);
  c.compliance = b.boolean("compliance", true);
  c.approach = b.boolean("approach", true);
  c.plan.dmp.forcing = ParseForcingMode(b.string("forcing", "gaussian"), b.file(), b.place("forcing"));
  const double bases = b.number("bases", 4);
  if (!(bases >= 1 && bases <= 1000) || bases != double(int(bases)))
    ThrowUserError(b.file(), b.place("bases"), "must be a whole number from 1 to 1000");
  c.plan.dmp.bases = int(bases);
  c.plan.dmp.K = b.number("K", c.plan.dmp.K);
  c.plan.dmp.D = b.number("D", c.plan.dmp.D);
  c.plan.dmp.width_scale = b.number("width", c.plan.dmp.width_scale);
  const std::string integrator = b.string("integrator", integratorName(c.plan.dmp.integrator));
  if (integrator == "euler") c.plan.dmp.integrator = DmpIntegrator::kEuler;
  else if (integrator == "semi_implicit") c.plan.dmp.integrator = DmpIntegrator::kSemiImplicitEuler;
  else ThrowUserError(b.file(), b.place("integrator"), "expected euler or semi_implicit, got '" + integrator + "'");
  c.plan.orientation = ParseOrientationMode(b.string("orientation", "quaternion"), b.file(), b.place("orientation"));
  c.plan.align_demo = b.boolean("align_demo", true);
  if (b.has("demo")) c.demo_path = b.path("demo");
  if (b.has("pairs")) c.pairs_path = b.path("pairs");
  c.physics = ParseBedBathingPhysics(b.string("physics", "full"), b.file(), b.place("physics"));
  c.skin_stiffness_N_m = b.number("skin_stiffness_N_m", -1);
  c.skin_damping_N_s_m = b.number("skin_damping_N_s_m", -1);
  if (b.has("skin_stiffness_N_m") && c.skin_stiffness_N_m < 0)
    ThrowUserError(b.file(), b.place("skin_stiffness_N_m"), "must be >= 0 N/m (0: rigid)");
  if (b.has("skin_damping_N_s_m") && c.skin_damping_N_s_m < 0)
    ThrowUserError(b.file(), b.place("skin_damping_N_s_m"), "must be >= 0 N s/m");
  if (!c.session_path.empty())
    for (const char* key : {"tau", "zones", "force_limit_N", "compliance", "approach", "forcing", "bases", "K", "D",
                            "width", "integrator", "orientation", "align_demo", "demo", "pairs"})
      if (b.has(key)) ThrowUserError(b.file(), b.place(key), "cannot be combined with \"session\" (the session sets it)");
  ValidateBedBathingConfig(c, b.file(), place);
  try {
    return std::make_unique<BedBathingTask>(std::move(c), b.file());
  } catch (const UserError& e) {
    throw UserError(std::string(e.what()) + " (named by " + b.file() + ": driver)");
  }
}

void RegisterBedBathingReplayDriver() { RegisterReplayDriver("dmp_bed_bathing", MakeBedBathingReplayDriver); }

// ---- dmp run ----------------------------------------------------------------------

int BedBathingRecordEverySteps(double timestep_s) {
  const double n = std::round(kBedBathingRecordEverySteps * 0.001 / timestep_s);
  return n >= 1 && n < 1e6 ? int(n) : 1;
}

std::vector<std::string> BedBathingRecordCategories() {
  return {"time", "joint_positions", "joint_targets", "link_poses", "contact_forces", "markers"};
}

namespace {

// The tool link and the contact pairs of the scene's workflow robot: the
// cloth's pose, and the forces tool <-> person and rest of the robot <-> person.
void RecordedNames(const SceneDesc& desc, std::vector<std::string>* links,
                   std::vector<std::pair<std::string, std::string>>* pairs) {
  const RobotDesc* robot = WorkflowRobotDesc(desc);
  if (!robot) return;
  std::string tool_group = robot->group;
  if (!desc.workflow.tool_link.empty()) {
    links->push_back(robot->name + "/" + desc.workflow.tool_link);
    const auto g = robot->link_groups.find(desc.workflow.tool_link);
    if (g != robot->link_groups.end()) tool_group = g->second;
  }
  if (tool_group != robot->group) pairs->emplace_back(tool_group, kPersonGroup);
  pairs->emplace_back(robot->group, kPersonGroup);
}

}  // namespace

SimRecorderOptions BedBathingRecorderOptions(const Simulation& sim) {
  SimRecorderOptions o;
  o.categories = BedBathingRecordCategories();
  o.every_steps = BedBathingRecordEverySteps(sim.world().options().timestep);
  RecordedNames(sim.scene().desc(), &o.links, &o.contact_pairs);
  return o;
}

ReplayScript BedBathingRunScript(const BedBathingRunOptions& o) {
  RegisterBedBathingReplayDriver();
  ValidateBedBathingConfig(o, "teachbench dmp run", [](const std::string& key) {
    static const std::map<std::string, std::string> options = {
        {"arm", "--arm"},   {"tau", "--tau"},           {"force_limit_N", "--force-limit"},
        {"bases", "--bases"}, {"skin_stiffness_N_m", "--skin-stiffness"}, {"skin_damping_N_s_m", "--skin-damping"}};
    const auto it = options.find(key);
    return it != options.end() ? it->second : key;
  });
  const std::unique_ptr<BedBathingSession> session =
      o.session_path.empty() ? nullptr : std::make_unique<BedBathingSession>(LoadBedBathingSession(o.session_path));
  std::string scene = o.scene;
  if (scene.empty()) scene = session ? session->scene : "bed_bathing";
  const std::string scene_path = ResolveScenePath(scene);
  if (!IsFile(scene_path))
    ThrowUserError(scene_path, "", "scene file not found (give a path or a bundled scene name)");
  const SceneDesc desc = LoadScene(scene_path);
  nlohmann::json j;
  j["version"] = kScriptVersion;
  j["scene"] = fs::absolute(scene_path).lexically_normal().string();
  // a session's own mode unless the options ask for the preview (as the task decides)
  const BedBathingPhysics physics = o.physics == BedBathingPhysics::kFull && session ? session->physics : o.physics;
  const double dt = physics == BedBathingPhysics::kPreview ? kPreviewTimestep : kFullPhysicsTimestep;
  j["timestep"] = dt;
  const Stepper stepper = o.stepper != Stepper::kAuto ? o.stepper : session ? session->stepper : Stepper::kAuto;
  if (stepper != Stepper::kAuto) j["stepper"] = StepperName(stepper);
  j["driver"] = nlohmann::json::parse(BedBathingDriverJson(o));
  j["record"] = BedBathingRecordCategories();
  j["record_every_steps"] = BedBathingRecordEverySteps(dt);
  std::vector<std::string> links;
  std::vector<std::pair<std::string, std::string>> pairs;
  RecordedNames(desc, &links, &pairs);
  j["links"] = links;
  j["contact_pairs"] = nlohmann::json::array();
  for (const auto& [a, b] : pairs) j["contact_pairs"].push_back({a, b});
  std::vector<ReplayScript> runs = ParseReplayScript(j.dump(), "dmp_run");
  return runs.at(0);
}

BedBathingPlanRun RunBedBathingPlan(SceneDesc scene, const BedBathingPlan& plan, const BedBathingSettings& settings,
                                    BedBathingPhysics physics, const std::atomic<bool>* cancel,
                                    const SimulationOptions& sim_options) {
  auto task = std::make_unique<BedBathingTask>(plan, settings, physics);
  task->adjustScene(scene);
  SimulationOptions so = sim_options;
  if (physics == BedBathingPhysics::kPreview) so.timestep = kPreviewTimestep;
  Simulation sim(std::move(scene), so);
  BedBathingTask* t = task.get();
  TaskSession session(sim, std::move(task));
  BedBathingPlanRun out;
  const auto t0 = std::chrono::steady_clock::now();
  out.physics_steps = long(session.runToEnd(cancel));
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.sim_time_s = session.elapsed();
  out.cancelled = cancel && cancel->load(std::memory_order_relaxed) && !session.done();
  if (const BedBathingExecutor* ex = t->executor()) {
    out.motions = ex->metrics();
    out.samples = ex->samples();
    out.max_force_between_motions_N = ex->maxForceBetweenMotions();
    out.markers_total = ex->markers().size();
    out.markers_wiped = ex->markers().wiped();
    out.cumulative_reward = ex->cumulativeReward();
  }
  const std::string status = session.status();
  if (!out.cancelled && status != "ok") out.failure = status.rfind("failed: ", 0) == 0 ? status.substr(8) : status;
  out.stepper = sim.stepperName();
  out.solver = sim.world().solverStats();
  session.finish();
  return out;
}

std::string BedBathingRunResultToJson(const BedBathingRunResult& r) {
  nlohmann::json j = nlohmann::json::parse(MotionMetricsToJson(r.motions));
  j["arm"] = r.arm;
  j["tau"] = r.tau_scale;
  j["physics"] = bedBathingPhysicsName(r.physics);
  j["physics_steps"] = r.physics_steps;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["markers_wiped"] = r.markers_wiped;
  j["markers_total"] = r.markers_total;
  j["max_force_between_motions_N"] = r.max_force_between_motions_N;
  if (!r.stepper.empty()) j["stepper"] = r.stepper;
  if (!r.solver.empty()) j["solver"] = nlohmann::json::parse(r.solver);
  return j.dump();
}

BedBathingRunResult RunBedBathing(const BedBathingRunOptions& o, const ReplayRunOptions& run_options) {
  const ReplayScript script = BedBathingRunScript(o);
  BedBathingRunResult result;
  ReplayRunOptions ro = run_options;
  ro.overwrite = o.overwrite_recording;
  ro.sync_to_disk = true;  // a user's recording: every flush on disk
  ro.origin = "dmp run";
  ro.on_end = [&result](const Task& task, const Simulation& sim) {
    const auto& t = dynamic_cast<const BedBathingTask&>(task);
    result.arm = sim.scene().desc().person.arm_pose;
    result.tau_scale = t.tauScale();
    result.physics = t.physics();
    if (const BedBathingExecutor* ex = t.executor()) {
      result.motions = ex->metrics();
      result.markers_total = ex->markers().size();
      result.markers_wiped = ex->markers().wiped();
      result.max_force_between_motions_N = ex->maxForceBetweenMotions();
    }
  };
  const ReplayResult r = RunScript(script, o.recording_dir, ro);
  result.physics_steps = long(r.steps);
  result.sim_time_s = r.sim_time_s;
  result.wall_time_s = r.wall_time_s;
  result.dir = r.dir;
  result.stepper = r.stepper;
  result.solver = r.solver;
  result.stepper_note = r.stepper_note;
  if (r.status != "ok") result.failure = r.status.rfind("failed: ", 0) == 0 ? r.status.substr(8) : r.status;
  return result;
}

}  // namespace tb
