// Bed-bathing execution speed (physics steps per second of the full four-motion
// run) with compliance on vs off, and, with the UI, the headless frame time
// while a DMP panel slider is dragged (live re-learn + re-rollout) vs idle.
// Report ratios: on/off and drag/idle.
#include <benchmark/benchmark.h>

#include <string>

#include "bench/bed_bathing_plan_setup.h"
#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/executor.h"
#include "engine/workflows/bed_bathing/task.h"

#ifdef TB_BED_BATHING_BENCH_UI
#include "ui/panels/dmp_panel.h"
#include "ui/headless.h"
#endif

namespace {

void BM_BedBathingRun(benchmark::State& state) {
  tb::BedBathingRunOptions o;
  o.tau_scale = 2.0;
  o.compliance = state.range(0) != 0;
  long steps = 0;
  for (auto _ : state) steps += tb::RunBedBathing(o).physics_steps;
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.SetLabel(o.compliance ? "compliance on" : "compliance off");
}
BENCHMARK(BM_BedBathingRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// The stepping alone of the four-motion run (tau 2, straight arm, compliance
// on), the plan learned once: arg 0 the full physics with one ODE space and
// ODE's maximal coordinates (the baseline before split spaces), 1 the full
// physics, 2 the preview physics, 3 the full physics in ODE's maximal
// coordinates (the baseline before joint-space stepping). Report ratios
// against arg 0 or 3.
void BM_BedBathingPlanRun(benchmark::State& state) {
  const tb::bench::BedBathingPlanSetup setup = tb::bench::MakeBedBathingPlanSetup();
  tb::SimulationOptions so;
  so.split_spaces = state.range(0) != 0;
  so.stepper = (state.range(0) == 1 || state.range(0) == 2) ? tb::Stepper::kAuto : tb::Stepper::kOde;
  const tb::BedBathingPhysics physics = state.range(0) == 2 ? tb::BedBathingPhysics::kPreview : tb::BedBathingPhysics::kFull;
  long steps = 0;
  double stepping = 0, simulated = 0;
  for (auto _ : state) {
    const tb::BedBathingPlanRun r = tb::RunBedBathingPlan(setup.desc, setup.plan, {}, physics, nullptr, so);
    steps += r.physics_steps;
    stepping += r.wall_time_s;
    simulated += r.sim_time_s;
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  state.counters["stepping_ms"] = 1e3 * stepping / double(state.iterations());
  state.counters["real_time_x"] = simulated / stepping;
  const char* labels[] = {"full, one space, maximal coordinates", "full", "preview", "full, maximal coordinates"};
  state.SetLabel(labels[state.range(0)]);
}
BENCHMARK(BM_BedBathingPlanRun)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(5);

// The contact solvers on the full four-motion run (issue 24): arg 0 the
// landed one (warm Gauss-Seidel, subspace minimisation), 1 Dantzig alone,
// 2 warm Gauss-Seidel alone, 3 cold Gauss-Seidel to 2000 sweeps (the solver
// before), 4 the landed one with the Dantzig fallback, 5 the landed one
// with a 1000-sweep cap. Counters: the solves,
// sweeps, unconverged, worst residual, and each motion's max and mean force.
void BM_BedBathingSolver(benchmark::State& state) {
  const tb::bench::BedBathingPlanSetup setup = tb::bench::MakeBedBathingPlanSetup();
  tb::SimulationOptions so;
  const int v = int(state.range(0));
  if (v == 1) so.contact_solver.method = tb::LcpMethod::kDantzig;
  if (v == 2 || v == 3) so.contact_solver.subspace = false;
  if (v == 3) {
    so.contact_solver.warm_start = false;
    so.contact_solver.max_sweeps = 2000;
  }
  if (v == 4) so.contact_solver.dantzig_fallback = true;
  if (v == 5) so.contact_solver.max_sweeps = 1000;
  tb::BedBathingPlanRun r;
  double stepping = 0;
  for (auto _ : state) {
    r = tb::RunBedBathingPlan(setup.desc, setup.plan, {}, tb::BedBathingPhysics::kFull, nullptr, so);
    stepping += r.wall_time_s;
  }
  state.counters["stepping_ms"] = 1e3 * stepping / double(state.iterations());
  state.counters["solves"] = double(r.solver.solves);
  state.counters["sweeps"] = r.solver.solves ? double(r.solver.sweeps) / double(r.solver.solves) : 0.0;
  state.counters["unconverged"] = double(r.solver.unconverged);
  state.counters["fallbacks"] = double(r.solver.fallbacks);
  state.counters["worst_res"] = r.solver.worst_residual;
  for (size_t i = 0; i < r.motions.size(); ++i) {
    state.counters["max" + std::to_string(i)] = r.motions[i].max_force_N;
    state.counters["mean" + std::to_string(i)] = r.motions[i].mean_force_N;
  }
  const char* labels[] = {"landed", "dantzig", "warm gauss-seidel", "cold gauss-seidel 2000", "landed + dantzig fallback", "landed, cap 1000"};
  state.SetLabel(labels[v]);
}
BENCHMARK(BM_BedBathingSolver)->DenseRange(0, 5)->Unit(benchmark::kMillisecond)->Iterations(1);

#ifdef TB_BED_BATHING_BENCH_UI
// Headless GUI frames with the DMP panel: idle (mouse outside) vs the tau
// slider held and moved every frame (each frame re-learns the four DMPs and
// re-rolls out the selected motion).
void RunPanelFrames(benchmark::State& state, bool drag) {
  tb::Workbench::Options opt;
  opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json";
  opt.config_dir = "/tmp/tb_tasks_bench_config";
  opt.load_fonts = false;
  tb::HeadlessWorkbench hw(1100, 2000, opt);
  auto panel = std::make_unique<tb::DmpPanel>(hw.workbench());
  tb::DmpPanel* p = panel.get();
  hw.workbench().addPanel(std::move(panel));
  hw.moveMouse(-1, -1);
  hw.moveMouse(-1, -1);
  const tb::UiRect r = p->itemRect("tau");
  if (drag) hw.moveMouse(r.cx(), r.cy(), true);
  int k = 0;
  const int relearns = p->relearnCount();
  for (auto _ : state) {
    if (drag) hw.moveMouse(r.x + r.w * (0.3 + 0.4 * (k++ % 2)), r.cy(), true);
    else hw.moveMouse(-1, -1);
    benchmark::DoNotOptimize(hw.capture().rgba[0]);
  }
  state.counters["relearns"] = double(p->relearnCount() - relearns);
}
void BM_DmpPanelIdleFrame(benchmark::State& state) { RunPanelFrames(state, false); }
void BM_DmpPanelSliderDragFrame(benchmark::State& state) { RunPanelFrames(state, true); }
BENCHMARK(BM_DmpPanelIdleFrame)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_DmpPanelSliderDragFrame)->Unit(benchmark::kMillisecond)->MinTime(2.0);
#endif

}  // namespace
