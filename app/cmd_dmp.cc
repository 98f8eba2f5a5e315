// `teachbench dmp learn|rollout`: DMPs from the command line (workflow B).
#include <cstdio>
#include <memory>

#include "app/command.h"
#include "engine/motion/dmp_cli.h"

namespace tb {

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
  reg.add(r, [roll, tau, dt, dur, tau_opt, dt_opt, dur_opt] {
    if (tau_opt->count()) roll->tau = *tau;
    if (dt_opt->count()) roll->dt = *dt;
    if (dur_opt->count()) roll->duration = *dur;
    std::printf("%s\n", RunDmpRollout(*roll).c_str());
    return 0;
  });
}

}  // namespace tb
