#include "engine/workflows/bed_bathing/task.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/report.h"

namespace tb {

namespace fs = std::filesystem;

// ---- config --------------------------------------------------------------------

void ValidateBedBathingConfig(const BedBathingConfig& c, const ConfigSource& s) {
  const std::string& file = s.file;
  auto got = [](double x) { return ", got " + FormatJsonNumber(x); };
  if (!c.arm.empty() && c.arm != "straight" && c.arm != "flexed")
    ThrowUserError(file, s.at("arm"), "expected straight or flexed, got '" + c.arm + "'");
  if (!(c.tau_scale > 0) || c.tau_scale > 100)
    ThrowUserError(file, s.at("tau"),
                   "must be in (0, 100]: each DMP runs tau x its demonstrated duration" + got(c.tau_scale));
  if (!(c.force_limit_N > 0) || !std::isfinite(c.force_limit_N))
    ThrowUserError(file, s.at("force_limit_N"), "must be a positive force (N)" + got(c.force_limit_N));
  const int bases = c.plan.dmp.bases;
  if (bases < 1 || bases > 1000)
    ThrowUserError(file, s.at("bases"), "must be a whole number from 1 to 1000" + got(bases));
  if (!(c.plan.dmp.K > 0) || !std::isfinite(c.plan.dmp.K))
    ThrowUserError(file, s.at("K"), "must be a positive spring constant" + got(c.plan.dmp.K));
  if (!std::isfinite(c.plan.dmp.D))
    ThrowUserError(file, s.at("D"), "must be a finite damping (or left out: 2 sqrt(K))" + got(c.plan.dmp.D));
  if (!(c.plan.dmp.width_scale > 0) || !std::isfinite(c.plan.dmp.width_scale))
    ThrowUserError(file, s.at("width"), "must be a positive width scale" + got(c.plan.dmp.width_scale));
  if (!std::isfinite(c.skin_stiffness_N_m) || c.skin_stiffness_N_m > 1e9)
    ThrowUserError(file, s.at("skin_stiffness_N_m"),
                   "must be a stiffness in [0, 1e9] N/m (0: rigid)" + got(c.skin_stiffness_N_m));
  if (!std::isfinite(c.skin_damping_N_s_m) || c.skin_damping_N_s_m > 1e7)
    ThrowUserError(file, s.at("skin_damping_N_s_m"),
                   "must be a damping in [0, 1e7] N s/m" + got(c.skin_damping_N_s_m));
}

BedBathingConfig BedBathingConfigFromJson(const ScriptBlock& b) {
  BedBathingConfig c;
  if (b.has("session")) c.session_path = b.path("session");
  c.arm = b.string("arm", "");
  c.tau_scale = b.number("tau", 2.0);
  if (b.has("zones")) c.zones_path = b.path("zones");
  c.force_limit_N = b.number("force_limit_N", 10.0);
  c.compliance = b.boolean("compliance", true);
  c.approach = b.boolean("approach", true);
  c.plan.dmp.forcing = ParseForcingMode(b.string("forcing", "gaussian"), b.file(), b.place("forcing"));
  if (const JsonValue bases = b.find("bases")) c.plan.dmp.bases = int(bases.asInteger(1, 1000));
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
  return c;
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

BedBathingInputs LoadBedBathingInputs(const BedBathingConfig& c, const ConfigSource& source) {
  // a file's own error, and which key or option named it
  auto named = [&source](const std::string& key, const auto& load) {
    try {
      return load();
    } catch (const UserError& e) {
      throw UserError(std::string(e.what()) + " (named by " + source.file + ": " + source.at(key) + ")");
    }
  };
  BedBathingInputs in;
  if (!c.session_path.empty()) {
    in.session = named("session", [&] { return LoadBedBathingSession(c.session_path); });
    const BedBathingSession& s = *in.session;
    if (s.demo_path.empty()) {  // the bundled demo and its stroke times
      in.pairs = LoadWipePairs(BundledWipePairsPath());
      in.demo = LoadWipeDemo(BundledWipeDemoPath(), in.pairs);
    } else {
      in.pairs.descending = s.descending;
      in.pairs.ascending = s.ascending;
      in.demo = named("session", [&] { return LoadWipeDemo(s.demo_path, in.pairs); });
    }
    in.zones = s.zones;
    return in;
  }
  in.pairs = c.pairs_path.empty() ? LoadWipePairs(BundledWipePairsPath())
                                  : named("pairs", [&] { return LoadWipePairs(c.pairs_path); });
  in.demo = c.demo_path.empty() ? LoadWipeDemo(BundledWipeDemoPath(), in.pairs)
                                : named("demo", [&] { return LoadWipeDemo(c.demo_path, in.pairs); });
  if (!c.zones_path.empty()) in.zones = named("zones", [&] { return LoadAvoidZones(c.zones_path); });
  return in;
}

BedBathingRunSetup PrepareBedBathingRun(const BedBathingConfig& o, const BedBathingInputs& in, const PersonBody& person,
                                        bool flexed) {
  const BedBathingSession* session = in.session ? &*in.session : nullptr;
  // a session's pairs; an explicit pairs file's; otherwise the four pairs
  // computed for this person (for the bundled scenes, the bundled file's)
  const std::vector<WipeMotionSpec> motions =
      session ? session->motions
              : !o.pairs_path.empty() ? (flexed ? in.pairs.flexed : in.pairs.straight) : MakeWipeMotions(person, flexed);
  BedBathingRunSetup setup;
  BedBathingPlanOptions po = o.plan;
  po.tau_scale = o.tau_scale;
  setup.settings.zones = in.zones;
  if (session) {
    setup.settings.compliance = session->compliance;
    po = session->plan;
  } else {
    setup.settings.compliance.force_limit_N = o.force_limit_N;
    setup.settings.compliance.retreat = o.compliance;
    setup.settings.compliance.approach = o.compliance && o.approach;
  }
  setup.tau_scale = po.tau_scale;
  setup.plan = MakeBedBathingPlan(in.demo, motions, po);
  return setup;
}

// ---- the task --------------------------------------------------------------------

struct BedBathingTask::Inputs {
  BedBathingConfig config;
  ConfigSource source;
  BedBathingInputs files;
};

BedBathingTask::BedBathingTask(BedBathingConfig config, ConfigSource source) : inputs_(std::make_unique<Inputs>()) {
  ValidateBedBathingConfig(config, source);
  inputs_->config = std::move(config);
  inputs_->source = std::move(source);
  // read now, once, so a bad file fails when the script is loaded, before any run
  inputs_->files = LoadBedBathingInputs(inputs_->config, inputs_->source);
  const BedBathingConfig& c = inputs_->config;
  const BedBathingSession* s = session();
  tau_scale_ = s ? s->plan.tau_scale : c.tau_scale;
  // a session's own mode unless the script or command line asks for the preview
  physics_ = s && c.physics == BedBathingPhysics::kFull ? s->physics : c.physics;
}

BedBathingTask::BedBathingTask(BedBathingPlan plan, BedBathingSettings settings, BedBathingPhysics physics)
    : plan_(std::make_unique<BedBathingPlan>(std::move(plan))), settings_(std::move(settings)), physics_(physics) {
  if (!plan_->empty() && !(*plan_)[0].segments.empty()) {
    const BedBathingSegment& s = (*plan_)[0].segments[0];
    tau_scale_ = s.dmp.tau() > 0 ? s.tau_s / s.dmp.tau() : 0.0;
  }
}

BedBathingTask::~BedBathingTask() = default;

const BedBathingSession* BedBathingTask::session() const {
  return inputs_ && inputs_->files.session ? &*inputs_->files.session : nullptr;
}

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
    ThrowUserError(inputs_ && !inputs_->source.file.empty() ? inputs_->source.file : desc.source_path, "scene",
                   "the bed-bathing task needs a scene with a person (e.g. bed_bathing)");
  if (inputs_) {
    BedBathingRunSetup setup = PrepareBedBathingRun(inputs_->config, inputs_->files, sim.scene().person(),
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

BedBathingResult BedBathingTask::result() const {
  BedBathingResult r;
  r.tau_scale = tau_scale_;
  r.physics = physics_;
  if (const BedBathingExecutor* ex = executor_.get()) {
    r.motions = ex->metrics();
    r.samples = ex->samples();
    r.phase = ex->phase();
    r.markers_total = ex->markers().size();
    r.markers_wiped = ex->markers().wiped();
    r.cumulative_reward = ex->cumulativeReward();
    r.max_force_between_motions_N = ex->maxForceBetweenMotions();
  }
  return r;
}

std::string BedBathingTaskSummaryJson(const BedBathingResult& r) {
  nlohmann::json j = nlohmann::json::parse(MotionMetricsToJson(r.motions));
  j["phase"] = bedBathingPhaseName(r.phase);
  j["tau"] = r.tau_scale;
  j["physics"] = bedBathingPhysicsName(r.physics);
  j["markers_wiped"] = r.markers_wiped;
  j["markers_total"] = r.markers_total;
  j["cumulative_reward"] = r.cumulative_reward;
  j["max_force_between_motions_N"] = r.max_force_between_motions_N;
  return j.dump();
}

std::string BedBathingTask::summaryJson() const { return executor_ ? BedBathingTaskSummaryJson(result()) : std::string(); }

// ---- the replay-script driver ------------------------------------------------------

std::unique_ptr<Task> MakeBedBathingReplayDriver(const ScriptBlock& b) {
  return std::make_unique<BedBathingTask>(BedBathingConfigFromJson(b), BlockSource(b));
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

ConfigSource DmpRunSource() {
  ConfigSource s;
  s.file = "teachbench dmp run";
  s.place = [](const std::string& key) {
    static const std::map<std::string, std::string> options = {
        {"arm", "--arm"},       {"tau", "--tau"},         {"force_limit_N", "--force-limit"},
        {"bases", "--bases"},   {"zones", "--zones"},     {"demo", "--demo"},
        {"pairs", "--pairs"},   {"session", "--session"}, {"skin_stiffness_N_m", "--skin-stiffness"},
        {"skin_damping_N_s_m", "--skin-damping"}, {"physics", "--physics"}};
    const auto it = options.find(key);
    return it != options.end() ? it->second : key;
  };
  return s;
}

namespace {

// The built-in script of `task` (made from `o`): no JSON, the scene loaded once.
ReplayScript ScriptFor(std::unique_ptr<BedBathingTask> task, const BedBathingRunOptions& o, const ConfigSource& source) {
  const BedBathingConfig& config = o;
  std::string scene = o.scene;
  if (scene.empty()) scene = task->session() ? task->session()->scene : "bed_bathing";
  const std::string scene_path = ResolveScenePath(scene);
  if (!IsFile(scene_path))
    ThrowUserError(scene_path, "", "scene file not found (give a path or a bundled scene name)");
  auto desc = std::make_shared<const SceneDesc>(LoadScene(scene_path));  // once: the run uses it
  ReplayScript s;
  s.file = "dmp_run";
  s.name = "dmp_run";
  s.scene_path = fs::absolute(scene_path).lexically_normal().string();
  s.scene_desc = desc;
  // a session's own mode unless the options ask for the preview (as the task decides)
  s.timestep = task->physics() == BedBathingPhysics::kPreview ? kPreviewTimestep : kFullPhysicsTimestep;
  // --stepper, else the session's, else the scene's rule
  s.stepper = o.stepper != Stepper::kAuto ? o.stepper : task->session() ? task->session()->stepper : Stepper::kAuto;
  s.duration_s = 0;  // until the task finishes
  s.driver_type = "dmp_bed_bathing";
  s.driver_json = BedBathingDriverJson(config);  // what meta.json records
  s.record = BedBathingRecordCategories();
  s.record_every_steps = BedBathingRecordEverySteps(s.timestep);
  RecordedNames(*desc, &s.links, &s.contact_pairs);
  s.build = [config, source] { return std::make_unique<BedBathingTask>(config, source); };
  s.setTask(std::move(task));
  return s;
}

}  // namespace

ReplayScript BedBathingRunScript(const BedBathingRunOptions& o, const ConfigSource& source) {
  return ScriptFor(std::make_unique<BedBathingTask>(o, source), o, source);  // checked, files read: once
}

BedBathingResult RunBedBathingPlan(SceneDesc scene, const BedBathingPlan& plan, const BedBathingSettings& settings,
                                   BedBathingPhysics physics, const std::atomic<bool>* cancel,
                                   const SimulationOptions& sim_options) {
  auto task = std::make_unique<BedBathingTask>(plan, settings, physics);
  task->adjustScene(scene);
  SimulationOptions so = sim_options;
  if (physics == BedBathingPhysics::kPreview) so.timestep = kPreviewTimestep;
  Simulation sim(std::move(scene), so);
  BedBathingTask* t = task.get();
  TaskSession session(sim, std::move(task));
  const auto t0 = std::chrono::steady_clock::now();
  const long steps = long(session.runToEnd(cancel));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BedBathingResult out = t->result();
  out.arm = sim.scene().desc().person.arm_pose;
  out.physics_steps = steps;
  out.wall_time_s = wall;
  out.sim_time_s = session.elapsed();
  const bool cancelled = cancel && cancel->load(std::memory_order_relaxed) && !session.done();
  out.outcome = cancelled ? RunOutcome{RunStatus::kCancelled, ""} : session.status();
  out.stepper = sim.stepperName();
  out.solver = sim.world().solverStats();
  out.solver_json = SolverStatsJson(sim.world());
  session.finish();
  return out;
}

std::string BedBathingRunResultToJson(const BedBathingResult& r) {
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
  if (!r.solver_json.empty()) j["solver"] = nlohmann::json::parse(r.solver_json);
  return j.dump();
}

BedBathingResult RunBedBathing(const BedBathingRunOptions& o, const ReplayRunOptions& run_options,
                               const ConfigSource& source) {
  return RunBedBathing(std::make_unique<BedBathingTask>(o, source), o, source, run_options);  // checked, files read: once
}

BedBathingResult RunBedBathing(std::unique_ptr<BedBathingTask> made, const BedBathingRunOptions& o,
                               const ConfigSource& source, const ReplayRunOptions& run_options) {
  const BedBathingTask* task = made.get();
  ReplayScript script = ScriptFor(std::move(made), o, source);
  BedBathingResult result;
  ReplayRunOptions ro = run_options;
  ro.overwrite = o.overwrite_recording;
  ro.sync_to_disk = true;  // a user's recording: every flush on disk
  ro.origin = "dmp run";
  const auto on_end = run_options.on_end;
  ro.on_end = [&result, task, on_end](const Task& t, const Simulation& sim) {
    if (&t == task) result = task->result();  // the run's task is the one built here (the script's prepared one)
    result.arm = sim.scene().desc().person.arm_pose;
    if (on_end) on_end(t, sim);
  };
  const ReplayResult r = RunScript(script, o.recording_dir, ro);
  result.physics_steps = long(r.steps);
  result.sim_time_s = r.sim_time_s;
  result.wall_time_s = r.wall_time_s;
  result.dir = r.dir;
  result.outcome = r.status;
  result.stepper = r.stepper;
  result.solver_json = r.solver;
  result.stepper_note = r.stepper_note;
  return result;
}

}  // namespace tb
