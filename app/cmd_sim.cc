// `teachbench sim SCENE --seconds S [--json]` and `teachbench inspect ROBOT.urdf [--q JSON]`.
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/cli_util.h"
#include "app/command.h"
#include "engine/core/error.h"
#include "engine/model/inspect.h"
#include "engine/model/urdf_loader.h"
#include "engine/scene/sim_report.h"
#include "engine/scene/simulation.h"

namespace tb {

void RegisterSimCommands(CLI::App& app, CommandRegistry& reg) {
  struct SimOpt {
    std::string scene;
    double seconds = 5.0, dt = 0.001;
    bool json = false;
    std::string stepper = "auto";
  };
  auto o = std::make_shared<SimOpt>();
  auto* sim = app.add_subcommand("sim", "Run a scene headless and report steps, speed, contacts and a state hash");
  sim->add_option("SCENE", o->scene, "Scene file or bundled scene name")->required();
  sim->add_option("--seconds", o->seconds, "Simulated time (s)")->capture_default_str();
  sim->add_option("--dt", o->dt, "Physics timestep (s)")->capture_default_str();
  sim->add_flag("--json", o->json, "Print JSON instead of text");
  sim->add_option("--stepper", o->stepper,
                  "auto (joint space when every dynamic body is a fixed-base robot's link, else ODE; or the scene's "
                  "\"stepper\") | joint_space (exit 2 with the reason when the scene cannot) | ode")
      ->capture_default_str();
  reg.add(sim, [o] {
    if (!(o->seconds > 0) || o->seconds > 1e5) ThrowUserError("--seconds", "", "must be in (0, 100000]");
    CheckSimTimestep(o->dt);
    SimulationOptions so;
    so.timestep = o->dt;
    so.stepper = ParseStepperOption(o->stepper);
    const std::string scene_path = CheckedScenePath(o->scene);
    Simulation s(LoadScene(scene_path), so);
    SayStepperNote(s.stepperNote());
    const int64_t steps = int64_t(std::llround(o->seconds / o->dt));
    auto t0 = std::chrono::steady_clock::now();
    int64_t done = 0;
    for (; done < steps; ++done)
      if (s.step() == StepStatus::kDiverged) break;
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string report = SimReportJson(s, done, wall);
    if (o->json) {
      std::printf("%s\n", report.c_str());
    } else {
      const nlohmann::json j = nlohmann::json::parse(report);
      std::printf("scene %s: %" PRId64 " steps, %.3f s simulated in %.3f s wall (real-time factor %.1f)\n",
                  j["scene"].get<std::string>().c_str(), done, j["sim_time_s"].get<double>(), wall,
                  j["real_time_factor"].get<double>());
      for (const GroupPairStats& g : s.contactStats())
        std::printf("  contacts %s-%s: %d steps, max %.2f N, mean %.2f N\n", g.group_a.c_str(), g.group_b.c_str(),
                    g.steps_in_contact, g.max_force, g.steps_in_contact ? g.sum_force / g.steps_in_contact : 0.0);
      const SolverStats& st = s.world().solverStats();
      std::printf("stepper %s: %llu contact solves, %llu unconverged, worst residual %.3g\n", s.stepperName(),
                  (unsigned long long)st.solves, (unsigned long long)st.unconverged, st.worst_residual);
      std::printf("state hash %s\n", j["state_hash"].get<std::string>().c_str());
    }
    // A scene that blows up is the scene's problem (masses, sizes, gains), not
    // ours: one line on stderr naming the scene file and the body, exit 2.
    WarnUnconverged(s.world().solverStats().unconverged, s.world().solverStats().solves,
                    s.world().solverStats().worst_residual);
    if (s.world().diverged()) {
      std::fflush(stdout);
      std::fprintf(stderr, "teachbench: error: %s\n", SimDivergenceMessage(scene_path, s).c_str());
      return 2;
    }
    return 0;
  });

  struct InspectOpt {
    std::string urdf, q;
  };
  auto io = std::make_shared<InspectOpt>();
  auto* ins = app.add_subcommand("inspect", "Print a URDF's joints and link poses (root frame) as JSON");
  ins->add_option("ROBOT", io->urdf, "URDF file")->required();
  ins->add_option("--q", io->q, "Joint values as JSON, e.g. '{\"right_j1\": 0.5}' (others 0)");
  reg.add(ins, [io] {
    RobotModel m = LoadUrdf(io->urdf);
    std::map<std::string, double> q;
    if (!io->q.empty()) q = ParseJointValuesJson(m, io->q);
    std::printf("%s\n", InspectJson(m, q).c_str());
    return 0;
  });
}

}  // namespace tb
