// `teachbench dmp learn|rollout`: DMPs from the command line (the bed-bathing
// workflow: RL for Robotic Assisted Tasks, n.d., §4.2; docs/papers.md).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <sstream>
#include <string>
#include <vector>

#include "app/cli_util.h"
#include "app/command.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_cli.h"
#include "engine/workflows/bed_bathing/report.h"
#include "engine/workflows/bed_bathing/task.h"
#include "engine/workflows/bed_bathing/wipe_demo.h"

namespace tb {
namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
  }
  return out;
}

// A number of --taus; its range is the task's to check (naming --taus).
double parseTau(const std::string& text) {
  try {
    size_t used = 0;
    double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::out_of_range&) {
    ThrowUserError("--taus", "", "'" + text + "' is out of range; give durations scales in (0, 100]");
  } catch (const std::exception&) {
  }
  ThrowUserError("--taus", "", "expected comma-separated numbers, got '" + text + "'");
}

// `dmp sweep`'s names for the config's keys.
ConfigSource DmpSweepSource() {
  ConfigSource s;
  s.file = "teachbench dmp sweep";
  s.place = [](const std::string& key) {
    if (key == "tau") return std::string("--taus");
    if (key == "arm") return std::string("--arms");
    return DmpRunSource().at(key);
  };
  return s;
}

void printRun(const BedBathingResult& r) {
  std::printf("arm %s, tau %.2f x demo duration, %s physics: %ld steps, %.2f s simulated in %.3f s, %d/%d markers "
              "wiped\n",
              r.arm.c_str(), r.tau_scale, bedBathingPhysicsName(r.physics), r.physics_steps, r.sim_time_s,
              r.wall_time_s, r.markers_wiped, r.markers_total);
  std::printf("%s", FormatMotionMetricsTable(r.motions).c_str());
  std::printf("max force between motions (approach, transitions): %.2f N\n", r.max_force_between_motions_N);
  if (!r.solver_json.empty()) std::printf("stepper %s, contact solves %s\n", r.stepper.c_str(), r.solver_json.c_str());
}

// The run's stepper note and any unconverged contact solves, once on stderr.
void sayPhysics(const BedBathingResult& r, bool note = true) {
  if (note) SayStepperNote(r.stepper_note);
  const std::string& s = r.solver_json;
  auto field = [&](const char* key) {
    const size_t at = s.find(std::string("\"") + key + "\": ");
    return at == std::string::npos ? 0.0 : std::atof(s.c_str() + at + std::strlen(key) + 4);
  };
  WarnUnconverged((unsigned long long)field("unconverged"), (unsigned long long)field("solves"), field("worst_residual"));
}

}  // namespace

void RegisterDmpCommands(CLI::App& app, CommandRegistry& reg) {
  auto* dmp = app.add_subcommand("dmp", "Learn, roll out and run Dynamic Movement Primitives");
  dmp->require_subcommand(1);

  auto learn = std::make_shared<DmpLearnCliOptions>();
  auto* l = dmp->add_subcommand("learn", "Learn a DMP from a demonstration CSV (t, then one column per dimension)");
  l->add_option("DEMO", learn->demo_path, "Demonstration CSV: header row, first column t (s)")->required();
  l->add_option("--out", learn->out_path, "DMP file to write (JSON)")->required();
  l->add_option("--K", learn->K, "Spring constant K")->capture_default_str();
  auto d = std::make_shared<double>(0.0);
  auto* d_opt = l->add_option("--D", *d, "Damping D (default 2*sqrt(K))");
  l->add_option("--bases", learn->bases, "Number of Gaussian basis functions")->capture_default_str();
  l->add_option("--width", learn->width, "Gaussian width scale (1: neighbours cross at half height)")->capture_default_str();
  l->add_option("--forcing", learn->forcing, "gaussian | ros (ROS dmp compatible: linear interpolation of f_target)")
      ->capture_default_str();
  l->add_option("--orientation", learn->orientation, "quaternion | components (7-D pose demos)")->capture_default_str();
  l->add_option("--integrator", learn->integrator, "euler | semi_implicit")->capture_default_str();
  l->add_flag("--overwrite", learn->overwrite, "Replace an existing --out file");
  reg.add(l, [learn, d, d_opt] {
    if (d_opt->count() > 0) learn->D = *d;
    std::printf("%s\n", RunDmpLearn(*learn).c_str());
    return 0;
  });

  auto roll = std::make_shared<DmpRolloutCliOptions>();
  auto tau = std::make_shared<double>(0.0), dt = std::make_shared<double>(0.0), dur = std::make_shared<double>(0.0);
  auto* r = dmp->add_subcommand("rollout", "Roll a DMP out to a trajectory CSV (same layout as the demonstration)");
  r->add_option("DMP", roll->dmp_path, "DMP file (JSON)")->required();
  r->add_option("--out", roll->out_path, "Trajectory CSV to write")->required();
  r->add_option("--start", roll->start, "New start, comma-separated in the demo's column order");
  r->add_option("--goal", roll->goal, "New goal, comma-separated in the demo's column order");
  auto* tau_opt = r->add_option("--tau", *tau, "Duration scale tau (s)");
  auto* dt_opt = r->add_option("--dt", *dt, "Integration step (s)");
  auto* dur_opt = r->add_option("--duration", *dur, "Rollout length (s), default tau");
  r->add_flag("--overwrite", roll->overwrite, "Replace an existing --out file");
  reg.add(r, [roll, tau, dt, dur, tau_opt, dt_opt, dur_opt] {
    if (tau_opt->count()) roll->tau = *tau;
    if (dt_opt->count()) roll->dt = *dt;
    if (dur_opt->count()) roll->duration = *dur;
    std::printf("%s\n", RunDmpRollout(*roll).c_str());
    return 0;
  });

  // dmp run: the four wipe motions in the bed-bathing scene
  auto run = std::make_shared<BedBathingRunOptions>();
  auto json_out = std::make_shared<bool>(false);
  auto no_compliance = std::make_shared<bool>(false), no_approach = std::make_shared<bool>(false);
  auto* u = dmp->add_subcommand("run", "Execute the four wipe motions (descending/ascending x 2) in the bed-bathing scene");
  run->scene.clear();  // "": bed_bathing, or the session's scene
  u->add_option("--session", run->session_path,
                "Session saved by the DMP panel (Save session): its scene, demo, learning, tau, compliance, pairs, zones");
  u->add_option("--scene", run->scene, "Scene name or file (default: bed_bathing, or the session's)");
  u->add_option("--tau", run->tau_scale, "Duration scale: each DMP runs tau x its demonstrated duration")
      ->capture_default_str();
  u->add_option("--arm", run->arm, "straight | flexed (default: the scene's)");
  u->add_option("--zones", run->zones_path, "Avoid zones JSON (teachbench-avoid-zones)");
  u->add_option("--force-limit", run->force_limit_N, "Compliance force limit on the person (N)")->capture_default_str();
  u->add_flag("--no-compliance", *no_compliance, "No force retreat and no contact approach");
  u->add_flag("--no-approach", *no_approach, "Force retreat only (the thesis's Table 4 setup)");
  u->add_option("--demo", run->demo_path, "Demonstration CSV (default: the bundled wipe)");
  u->add_option("--pairs", run->pairs_path, "Start/goal pairs JSON (default: computed for the scene's person)");
  auto forcing = std::make_shared<std::string>("gaussian"), orient = std::make_shared<std::string>("quaternion");
  u->add_option("--forcing", *forcing, "gaussian | ros (ROS dmp compatible, reproduces the thesis's paths)")
      ->capture_default_str();
  u->add_option("--bases", run->plan.dmp.bases, "Gaussian basis functions")->capture_default_str();
  u->add_option("--orientation", *orient, "quaternion | components")->capture_default_str();
  auto no_align = std::make_shared<bool>(false);
  u->add_flag("--no-align-demo", *no_align,
              "Learn each part from the demo as it is (the thesis's split) instead of turned onto its start->goal");
  u->add_option("--skin-stiffness", run->skin_stiffness_N_m, "Person's skin stiffness (N/m, 0: rigid; default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  u->add_option("--skin-damping", run->skin_damping_N_s_m, "Person's skin damping (N s/m; default: the scene's)")
      ->check(CLI::NonNegativeNumber);
  auto physics = std::make_shared<std::string>("full");
  u->add_option("--physics", *physics,
                "full (the arm's dynamics in joint coordinates, ODE contacts) | preview (the links kinematic at the IK solution, the tool "
                "on a shadow of the servoed arm: about twice as fast, max and mean forces within 15 % or 1 N of full)")
      ->capture_default_str();
  auto stepper = std::make_shared<std::string>("auto");
  u->add_option("--stepper", *stepper,
                "auto (the session's or the scene's; joint space when every dynamic body is the arm's) | joint_space "
                "(exit 2 with the reason when the scene cannot) | ode")
      ->capture_default_str();
  u->add_option("--out", run->recording_dir, "Write the run as a recording into this folder");
  u->add_flag("--overwrite", run->overwrite_recording, "Replace an existing recording in --out");
  u->add_flag("--json", *json_out, "Print the metrics as JSON");
  reg.add(u, [u, run, json_out, no_compliance, no_approach, forcing, orient, no_align, physics, stepper] {
    if (!run->session_path.empty())
      for (const char* opt : {"--tau", "--zones", "--force-limit", "--no-compliance", "--no-approach", "--demo",
                              "--pairs", "--forcing", "--bases", "--orientation", "--no-align-demo"})
        if (u->count(opt) > 0)
          ThrowUserError(opt, "", std::string("cannot be combined with --session (the session sets it; edit it in ") +
                                      "the DMP panel or the file)");
    run->plan.align_demo = !*no_align;
    run->plan.dmp.forcing = ParseForcingMode(*forcing, "--forcing", "");
    run->plan.orientation = ParseOrientationMode(*orient, "--orientation", "");
    run->compliance = !*no_compliance;
    run->approach = !*no_approach;
    run->physics = ParseBedBathingPhysics(*physics, "--physics", "");
    run->stepper = ParseStepperOption(*stepper);
    const BedBathingResult r = RunBedBathing(*run);
    sayPhysics(r);
    if (*json_out) std::printf("%s\n", BedBathingRunResultToJson(r).c_str());
    else printRun(r);
    if (!r.outcome.ok()) {
      std::fprintf(stderr, "teachbench: error: run failed: %s\n", r.outcome.reason().c_str());
      return 1;
    }
    return 0;
  });

  // dmp sweep: tau x arm pose, one table
  auto sweep = std::make_shared<BedBathingRunOptions>();
  auto taus = std::make_shared<std::string>("1.5,2,3"), arms = std::make_shared<std::string>("straight,flexed");
  auto sweep_json = std::make_shared<bool>(false), sweep_no_comp = std::make_shared<bool>(false);
  auto* w = dmp->add_subcommand("sweep", "Run the four wipe motions for several tau values and arm poses");
  w->add_option("--scene", sweep->scene, "Scene name or file")->capture_default_str();
  w->add_option("--taus", *taus, "Comma-separated duration scales")->capture_default_str();
  w->add_option("--arms", *arms, "Comma-separated arm poses (straight, flexed)")->capture_default_str();
  w->add_option("--zones", sweep->zones_path, "Avoid zones JSON");
  w->add_option("--force-limit", sweep->force_limit_N, "Compliance force limit (N)")->capture_default_str();
  w->add_flag("--no-compliance", *sweep_no_comp, "No force retreat and no contact approach");
  auto sweep_physics = std::make_shared<std::string>("full");
  w->add_option("--physics", *sweep_physics, "full | preview (as dmp run)")->capture_default_str();
  auto sweep_stepper = std::make_shared<std::string>("auto");
  w->add_option("--stepper", *sweep_stepper, "auto | joint_space | ode (as dmp run)")->capture_default_str();
  w->add_flag("--json", *sweep_json,
              "Print JSON: {\"runs\": [{\"arm\", \"tau\", \"motions\": [...], \"stepper\", \"solver\"}]}");
  reg.add(w, [sweep, taus, arms, sweep_json, sweep_no_comp, sweep_physics, sweep_stepper] {
    sweep->stepper = ParseStepperOption(*sweep_stepper);
    sweep->compliance = !*sweep_no_comp;
    sweep->physics = ParseBedBathingPhysics(*sweep_physics, "--physics", "");
    std::vector<double> tau_values;
    for (const std::string& t : splitList(*taus)) tau_values.push_back(parseTau(t));
    std::vector<std::string> arm_values = splitList(*arms);
    if (tau_values.empty()) ThrowUserError("--taus", "", "expected at least one value");
    if (arm_values.empty()) ThrowUserError("--arms", "", "expected straight and/or flexed");
    // every point's task first: a bad value or file fails before any run, named by its option
    const ConfigSource source = DmpSweepSource();
    struct Point {
      BedBathingRunOptions options;
      std::unique_ptr<BedBathingTask> task;
    };
    std::vector<Point> points;
    for (const std::string& arm : arm_values)
      for (double tau : tau_values) {
        Point p{*sweep, nullptr};
        p.options.arm = arm;
        p.options.tau_scale = tau;
        p.task = std::make_unique<BedBathingTask>(p.options, source);
        points.push_back(std::move(p));
      }
    std::string json = "{\"runs\": [";
    int failures = 0;
    bool first = true;
    bool noted = false;  // the stepper note once: every run has the same scene
    for (Point& p : points) {
      {
        const std::string& arm = p.options.arm;
        const double tau = p.options.tau_scale;
        const BedBathingResult r = RunBedBathing(std::move(p.task), p.options, source);
        sayPhysics(r, !noted);  // (and the unconverged solves of this run, if any)
        noted = true;
        if (!r.outcome.ok()) {
          ++failures;
          std::fprintf(stderr, "teachbench: arm %s tau %g failed: %s\n", arm.c_str(), tau, r.outcome.reason().c_str());
        }
        if (*sweep_json) {
          char head[128];
          std::snprintf(head, sizeof head, "%s{\"arm\": \"%s\", \"tau\": %g, ", first ? "" : ", ", arm.c_str(), tau);
          std::string m = MotionMetricsToJson(r.motions);
          m.pop_back();  // '}'
          json += head + m.substr(1) + ", \"stepper\": \"" + r.stepper + "\", \"solver\": " +
                  (r.solver_json.empty() ? std::string("null") : r.solver_json) + "}";
          first = false;
        } else {
          if (first) std::printf("%-9s %5s %s", "arm", "tau", FormatMotionMetricsTable({}).c_str());
          first = false;
          for (const MotionMetrics& mm : r.motions) {
            std::string row = FormatMotionMetricsTable({mm});
            row = row.substr(row.find('\n') + 1);
            std::printf("%-9s %5.2f %s", arm.c_str(), tau, row.c_str());
          }
        }
      }
    }
    if (*sweep_json) std::printf("%s]}\n", json.c_str());
    return failures ? 1 : 0;
  });

  // dmp demo: regenerate the bundled wipe demonstration and start/goal pairs
  auto demo_dir = std::make_shared<std::string>();
  auto* g = dmp->add_subcommand("demo", "Write the bed-bathing wipe demonstration CSV and its start/goal pairs JSON");
  g->add_option("--out", *demo_dir, "Folder to write into (e.g. assets/demos)")->required();
  reg.add(g, [demo_dir] {
    for (const std::string& p : WriteBundledWipeDemo(*demo_dir)) std::printf("wrote %s\n", p.c_str());
    return 0;
  });
}

}  // namespace tb
