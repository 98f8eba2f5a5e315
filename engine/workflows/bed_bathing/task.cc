#include "engine/workflows/bed_bathing/task.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/runner/sim_recorder.h"

namespace tb {
namespace {

struct DriverConfig {
  std::string file;
  BedBathingRunOptions run;  // tau, zones, force limit, compliance, plan options, demo / pairs paths
};

class BedBathingReplayDriver : public ReplayDriver {
 public:
  explicit BedBathingReplayDriver(DriverConfig c) : c_(std::move(c)) {
    pairs_ = LoadWipePairs(c_.run.pairs_path.empty() ? BundledWipePairsPath() : c_.run.pairs_path);
    demo_ = LoadWipeDemo(c_.run.demo_path.empty() ? BundledWipeDemoPath() : c_.run.demo_path, pairs_);
    // checked here so a bad script fails when it is loaded, before any run
    if (!c_.run.zones_path.empty()) LoadAvoidZones(c_.run.zones_path);
  }
  ~BedBathingReplayDriver() override = default;

  void attach(Simulation& sim, SimRecorder* recorder) override {
    const bool flexed = sim.scene().desc().person.arm_pose == "flexed";
    if (!sim.scene().desc().person.present)
      ThrowUserError(c_.file, "scene", "the dmp_bed_bathing driver needs a scene with a person (e.g. bed_bathing)");
    BedBathingRunSetup setup = PrepareBedBathingRun(c_.run, nullptr, sim.scene().person(), flexed);
    executor_ = std::make_unique<BedBathingExecutor>(sim, std::move(setup.plan), std::move(setup.settings));
    if (!recorder) return;
    recorder_ = recorder;
    // the last control sample, held between control steps (recorded every physics step by default)
    recorder->addStream("bed_bathing", StreamKind::kCustom,
                        {"force_on_person", "tool_force_on_person", "contact", "speed", "motion", "offset_x",
                         "offset_y", "offset_z", "lift", "commanded_x", "commanded_y", "commanded_z", "ik_error"},
                        {"N", "N", "", "m/s", "", "m", "m", "m", "m", "m", "m", "m", "m"},
                        [this](const Simulation&, double* row) {
                          const BedBathingSample& s = last_;
                          const double v[13] = {s.force_N,     s.tool_force_N,  s.contact ? 1.0 : 0.0, s.speed_m_s,
                                                double(s.motion), s.offset.x(), s.offset.y(),  s.offset.z(),
                                                s.lift_m,    s.commanded.x(), s.commanded.y(), s.commanded.z(),
                                                s.ik_error_m};
                          std::copy(v, v + 13, row);
                        });
    reward_stream_ = recorder->addEventStream("reward", StreamKind::kReward, BedBathingRewardColumns(),
                                              BedBathingRewardUnits());
    executor_->on_sample = [this](const BedBathingSample& s) { last_ = s; };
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

  void control(Simulation&, double) override {}  // the executor's own controller hook drives the arm

  // An upper bound for the script's default duration (the run ends when the
  // executor finishes): approach, four settles, the strokes at tau x their
  // demo time and the longest transitions between the bundled pairs.
  double duration() const override {
    const BedBathingSettings d;
    const double strokes = 2 * ((demo_.descending.t1 - demo_.descending.t0) + (demo_.ascending.t1 - demo_.ascending.t0));
    double longest = 0;
    for (const auto* arm : {&pairs_.straight, &pairs_.flexed})
      for (size_t m = 0; m + 1 < arm->size(); ++m)
        longest = std::max(longest, ((*arm)[m].segments.back().goal.head<3>() - (*arm)[m + 1].segments[0].start.head<3>()).norm());
    const double transition = std::max(0.6, longest / d.transition_speed_m_s) + 0.05;
    const double planned = d.approach_joint_time_s + d.approach_lift_m / d.approach_descent_speed_m_s +
                           4 * (d.settle_s + 0.05) + c_.run.tau_scale * strokes + 3 * transition;
    return 1.5 * planned + 5.0;
  }
  bool finished() const override { return executor_ && executor_->finished(); }
  std::string failure() const override {
    if (!executor_) return {};
    if (!executor_->failure().empty()) return executor_->failure();
    return {};
  }
  std::string summaryJson() const override {
    if (!executor_) return {};
    nlohmann::json j = nlohmann::json::parse(MotionMetricsToJson(executor_->metrics()));
    j["phase"] = bedBathingPhaseName(executor_->phase());
    j["tau"] = c_.run.tau_scale;
    j["markers_wiped"] = executor_->markers().wiped();
    j["markers_total"] = executor_->markers().size();
    j["cumulative_reward"] = executor_->cumulativeReward();
    j["max_force_between_motions_N"] = executor_->maxForceBetweenMotions();
    return j.dump();
  }
  void orphan() override {
    if (executor_) executor_->abandon();
  }

 private:
  DriverConfig c_;
  WipePairsFile pairs_;
  WipeDemo demo_;
  std::unique_ptr<BedBathingExecutor> executor_;
  SimRecorder* recorder_ = nullptr;
  int reward_stream_ = -1;
  BedBathingSample last_;
};

}  // namespace

std::unique_ptr<ReplayDriver> MakeBedBathingReplayDriver(const ScriptBlock& b) {
  DriverConfig c;
  c.file = b.file();
  BedBathingRunOptions& r = c.run;
  r.tau_scale = b.number("tau", 2.0);
  if (!(r.tau_scale > 0) || r.tau_scale > 100)
    ThrowUserError(b.file(), b.place("tau"), "must be in (0, 100]: each DMP runs tau x its demonstrated duration");
  if (b.has("zones")) r.zones_path = b.path("zones");
  r.force_limit_N = b.number("force_limit_N", 10.0);
  if (!(r.force_limit_N > 0)) ThrowUserError(b.file(), b.place("force_limit_N"), "must be a positive force (N)");
  r.compliance = b.boolean("compliance", true);
  r.approach = b.boolean("approach", true);
  r.plan.dmp.forcing = ParseForcingMode(b.string("forcing", "gaussian"), b.file(), b.place("forcing"));
  const double bases = b.number("bases", 4);
  if (!(bases >= 1 && bases <= 1000) || bases != double(int(bases)))
    ThrowUserError(b.file(), b.place("bases"), "must be a whole number from 1 to 1000");
  r.plan.dmp.bases = int(bases);
  r.plan.orientation = ParseOrientationMode(b.string("orientation", "quaternion"), b.file(), b.place("orientation"));
  r.plan.align_demo = b.boolean("align_demo", true);
  if (b.has("demo")) r.demo_path = b.path("demo");
  if (b.has("pairs")) r.pairs_path = b.path("pairs");
  try {
    return std::make_unique<BedBathingReplayDriver>(std::move(c));
  } catch (const UserError& e) {
    throw UserError(std::string(e.what()) + " (named by " + b.file() + ": driver)");
  }
}

void RegisterBedBathingReplayDriver() { RegisterReplayDriver("dmp_bed_bathing", MakeBedBathingReplayDriver); }

}  // namespace tb
