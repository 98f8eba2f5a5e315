// Physics steps per second of the bed_bathing scene at 1 ms: the arm holding
// still in the air (baseline) versus the washcloth pressed onto the person's
// forearm and wiping along it (contacts active). Real-time factor = steps/s / 1000.
#include <benchmark/benchmark.h>

#include "engine/model/kinematics.h"
#include "engine/scene/simulation.h"

namespace {

using namespace tb;

void Run(benchmark::State& state, bool wiping, bool collision_bits = true) {
  SimulationOptions so;
  so.collision_bits = collision_bits;
  Simulation sim(LoadScene(std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json"), so);
  const SimRobot& r = sim.robot(0);
  const PersonBody& person = sim.scene().person();
  IkSolver ik(r.model);
  IkTarget t;
  t.link = r.model.linkIndex("tool_cloth");
  Eigen::Matrix3d down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  t.orientation = r.desc.base_pose.linear().transpose() * down;
  Eigen::VectorXd q = sim.world().q(r.world_index);
  auto target_at = [&](double s) {
    // along the forearm, 1 cm below its top surface: the servo presses into the skin
    Eigen::Vector3d p = person.right_elbow + s * (person.right_wrist - person.right_elbow);
    p.z() += person.forearm_radius - 0.01 + 0.0025;
    return p;
  };
  t.position = r.desc.base_pose.inverse() * (wiping ? target_at(0.2) : target_at(0.2) + Eigen::Vector3d(0, 0, 0.25));
  ik.solve(t, q);
  sim.setJointPositions(0, q);
  for (int i = 0; i < 300; ++i) sim.step();
  int64_t steps = 0;
  double s = 0.2;
  for (auto _ : state) {
    if (wiping && steps % 20 == 0) {  // new IK target every 20 ms, wiping back and forth
      s = 0.2 + 0.5 * (0.5 - 0.5 * std::cos(steps * 1e-3));
      t.position = r.desc.base_pose.inverse() * target_at(s);
      ik.solve(t, q);
      sim.world().setJointTargets(r.world_index, q);
    }
    sim.step();
    ++steps;
  }
  state.counters["steps_per_s"] = benchmark::Counter(double(steps), benchmark::Counter::kIsRate);
  ContactTotal c = sim.world().contactTotal("tool", "person");
  state.counters["tool_person_N"] = c.force;
  state.counters["contacts"] = c.count;
}

void BM_BedBathingArmInAir(benchmark::State& state) { Run(state, false); }
void BM_BedBathingWiping(benchmark::State& state) { Run(state, true); }
// the baselines: every geom pair reaches the bounding-box test and nearCallback
void BM_BedBathingArmInAirNoCollisionBits(benchmark::State& state) { Run(state, false, false); }
void BM_BedBathingWipingNoCollisionBits(benchmark::State& state) { Run(state, true, false); }
BENCHMARK(BM_BedBathingArmInAirNoCollisionBits)->MinTime(1.0);
BENCHMARK(BM_BedBathingArmInAir)->MinTime(1.0);
BENCHMARK(BM_BedBathingWipingNoCollisionBits)->MinTime(1.0);
BENCHMARK(BM_BedBathingWiping)->MinTime(1.0);

}  // namespace
