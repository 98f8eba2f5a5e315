// teachbench against the MuJoCo peer benchmark (bench/peers/mujoco_bed), in
// one process: a whole 20 s-class run per iteration on each side. Every
// benchmark reports "sim_s" (simulated seconds per run), "steps_per_s"
// (physics steps per wall second of stepping) and "real_time_x" (simulated
// seconds per wall second), so the teachbench / MuJoCo ratio of real-time
// factors can be quoted; scripts/peer_compare.sh alternates the two sides and
// prints medians and that ratio. The timed part is the stepping alone on both
// sides (manual time): the model load, mj_resetData, Simulation::reset and the
// task's set-up are outside it, as the peer's bench.c times only its loop.
// Quote ratios from one sitting, never absolute figures.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cmath>
#include <string>

#include "bench/bed_bathing_plan_setup.h"
#include "engine/scene/person.h"
#include "engine/scene/scene.h"
#include "engine/scene/simulation.h"
#include "engine/workflows/bed_bathing/task.h"

namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The counters every benchmark here reports, from totals over all iterations.
void SetCounters(benchmark::State& state, double steps, double sim_s, double wall_s) {
  const double n = double(state.iterations());
  state.counters["sim_s"] = sim_s / n;
  state.counters["steps"] = steps / n;
  state.counters["steps_per_s"] = wall_s > 0 ? steps / wall_s : 0.0;
  state.counters["real_time_x"] = wall_s > 0 ? sim_s / wall_s : 0.0;
}

// The peer's bench.c, once per iteration on a reset mjData: 20 s at the
// model's 1 ms, joint targets at the pad-on-forearm pose q0 with joint 0
// sweeping +-0.10 rad over 10 s (along the arm) and joint 1 pressing 0.05 +-
// 0.02 rad over 2 s; counts the steps with any pad contact.
void BM_MujocoBed(benchmark::State& state) {
  char err[1000] = "";
  mjModel* m = mj_loadXML(TB_PEER_MUJOCO_BED_XML, nullptr, err, sizeof err);
  if (!m) {
    state.SkipWithError((std::string("mj_loadXML ") + TB_PEER_MUJOCO_BED_XML + ": " + err).c_str());
    return;
  }
  mjData* d = mj_makeData(m);
  const double seconds = 20.0;
  const long steps = long(seconds / m->opt.timestep);  // as bench.c computes it
  const double q0[7] = {-0.380, 1.798, -2.974, -2.595, 2.666, -2.663, -1.147};
  const int pad = mj_name2id(m, mjOBJ_GEOM, "pad");
  double total_steps = 0, total_sim = 0, total_wall = 0, total_contact = 0;
  for (auto _ : state) {
    mj_resetData(m, d);
    long contact_steps = 0;
    const Clock::time_point t0 = Clock::now();
    for (long i = 0; i < steps; i++) {
      const double t = d->time;
      for (int j = 0; j < 7; j++) d->ctrl[j] = q0[j];
      if (i == 0)
        for (int j = 0; j < 7; j++) d->qpos[j] = q0[j];
      d->ctrl[0] += 0.10 * std::sin(2 * M_PI * t / 10.0);         // sweep along the arm
      d->ctrl[1] -= 0.05 + 0.02 * std::sin(2 * M_PI * t / 2.0);  // press down a little
      mj_step(m, d);
      for (int c = 0; c < d->ncon; c++)
        if (d->contact[c].geom1 == pad || d->contact[c].geom2 == pad) {
          contact_steps++;
          break;
        }
    }
    const double wall = Seconds(t0, Clock::now());
    state.SetIterationTime(wall);
    total_wall += wall;
    total_steps += double(steps);
    total_sim += d->time;
    total_contact += double(contact_steps);
  }
  SetCounters(state, total_steps, total_sim, total_wall);
  state.counters["contact_steps"] = total_contact / double(state.iterations());
  state.SetLabel(std::string("mujoco ") + mj_versionString());
  mj_deleteData(d);
  mj_deleteModel(m);
}
BENCHMARK(BM_MujocoBed)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

// The full-physics plan run of tb_bed_bathing_bench's BM_BedBathingPlanRun/1
// (`teachbench dmp run --tau 2 --arm straight`: the four wipe motions, the arm
// in ODE, compliance on), the plan learned once. Contact is counted per
// control sample (not per physics step): "contact_samples" of "samples".
void BM_TeachbenchDmpRunFull(benchmark::State& state) {
  const tb::bench::BedBathingPlanSetup setup = tb::bench::MakeBedBathingPlanSetup();
  double total_steps = 0, total_sim = 0, total_wall = 0, samples = 0, contact_samples = 0;
  for (auto _ : state) {
    const tb::BedBathingPlanRun r =
        tb::RunBedBathingPlan(setup.desc, setup.plan, {}, tb::BedBathingPhysics::kFull, nullptr, {});
    if (!r.outcome.ok()) {
      state.SkipWithError(("run failed: " + r.outcome.reason()).c_str());
      return;
    }
    state.SetIterationTime(r.wall_time_s);  // the stepping alone
    total_wall += r.wall_time_s;
    total_steps += double(r.physics_steps);
    total_sim += r.sim_time_s;
    for (const tb::BedBathingSample& s : r.samples) {
      samples += 1;
      contact_samples += s.contact ? 1 : 0;
    }
  }
  SetCounters(state, total_steps, total_sim, total_wall);
  state.counters["samples"] = samples / double(state.iterations());
  state.counters["contact_samples"] = contact_samples / double(state.iterations());
  state.SetLabel("full physics, tau 2, straight arm");
}
BENCHMARK(BM_TeachbenchDmpRunFull)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

// `teachbench sim bed_bathing --seconds 20`: the default scene stepped 20 s at
// 1 ms with no task (the arm holds its initial pose; the peer always has
// contact, so compare with care). "contact_steps": steps with tool-person
// contact, the peer's pad-person count.
void BM_TeachbenchSim20s(benchmark::State& state) {
  tb::Simulation sim(tb::LoadScene(tb::ResolveScenePath("bed_bathing")));
  const int64_t steps = int64_t(std::llround(20.0 / 0.001));  // as the sim command computes it
  double total_steps = 0, total_sim = 0, total_wall = 0, total_contact = 0;
  for (auto _ : state) {
    sim.reset();
    int64_t done = 0;
    const Clock::time_point t0 = Clock::now();
    for (; done < steps; ++done)
      if (sim.step() == tb::StepStatus::kDiverged) break;
    const double wall = Seconds(t0, Clock::now());
    if (sim.world().diverged()) {
      state.SkipWithError(("diverged: " + sim.world().divergenceMessage()).c_str());
      return;
    }
    state.SetIterationTime(wall);
    total_wall += wall;
    total_steps += double(done);
    total_sim += sim.world().time();
    for (const tb::GroupPairStats& g : sim.contactStats())
      if ((g.group_a == "tool" && g.group_b == tb::kPersonGroup) || (g.group_b == "tool" && g.group_a == tb::kPersonGroup))
        total_contact += g.steps_in_contact;
  }
  SetCounters(state, total_steps, total_sim, total_wall);
  state.counters["contact_steps"] = total_contact / double(state.iterations());
  state.SetLabel("bed_bathing scene, no task");
}
BENCHMARK(BM_TeachbenchSim20s)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
