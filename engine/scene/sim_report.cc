#include "engine/scene/sim_report.h"

#include <cinttypes>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace tb {

void CheckSimTimestep(double dt) {
  if (!(dt > 0) || dt > 0.05) ThrowUserError("--dt", "", "must be in (0, 0.05] s");
}

std::string StateHashHex(uint64_t hash) {
  char text[32];
  std::snprintf(text, sizeof text, "%016" PRIx64, hash);
  return text;
}

std::string SimReportJson(const Simulation& s, int64_t steps, double wall) {
  const double sim_time = s.world().time();
  nlohmann::json j;
  j["scene"] = s.scene().desc().name;
  j["steps"] = steps;
  j["sim_time_s"] = sim_time;
  j["wall_time_s"] = wall;
  j["real_time_factor"] = wall > 0 ? sim_time / wall : 0.0;
  j["diverged"] = s.world().diverged();
  if (s.world().diverged()) j["status"] = s.statusMessage();
  j["state_hash"] = StateHashHex(s.world().stateHash());
  j["physics"] = nlohmann::json::parse(SolverStatsJson(s.world()));  // the stepper and its solves (issue 24)
  j["robots"] = nlohmann::json::object();  // the final state
  for (int i = 0; i < s.numRobots(); ++i) {
    const SimRobot& r = s.robot(i);
    const Eigen::VectorXd& q = s.world().q(r.world_index);
    const Eigen::VectorXd& qd = s.world().qd(r.world_index);
    j["robots"][r.desc.name] = {{"q", std::vector<double>(q.data(), q.data() + q.size())},
                                {"qd", std::vector<double>(qd.data(), qd.data() + qd.size())}};
  }
  j["contacts"] = nlohmann::json::array();
  for (const GroupPairStats& g : s.contactStats())
    j["contacts"].push_back({{"groups", {g.group_a, g.group_b}},
                             {"steps_in_contact", g.steps_in_contact},
                             {"max_force_N", g.max_force},
                             {"mean_force_N", g.steps_in_contact ? g.sum_force / g.steps_in_contact : 0.0}});
  return j.dump(2);
}

std::string SimDivergenceMessage(const std::string& scene_path, const Simulation& s) {
  return scene_path + ": " + s.world().divergenceMessage() +
         " (the physics diverged; check the masses, sizes and gains, or a smaller --dt)";
}

}  // namespace tb
