// What `teachbench sim --json` reports about a simulation after it stepped:
// shared by the CLI and the Python API (sim.report()), so both say the same.
#pragma once

#include <cstdint>
#include <string>

#include "engine/scene/simulation.h"

namespace tb {

// Throws UserError "--dt: must be in (0, 0.05] s" for a timestep `sim` refuses.
void CheckSimTimestep(double dt_s);

// World::stateHash() as 16 lowercase hex digits (what `sim --json` prints).
std::string StateHashHex(uint64_t hash);

// {"scene", "steps", "sim_time_s", "wall_time_s", "real_time_factor",
//  "diverged", "status" (when diverged), "state_hash", "contacts": [{"groups",
//  "steps_in_contact", "max_force_N", "mean_force_N"}]}, indented by 2.
// `steps` and `wall_time_s` are the caller's (what it ran and how long it took).
std::string SimReportJson(const Simulation& sim, int64_t steps, double wall_time_s);

// The line `sim` prints (after "teachbench: error: ") for a simulation whose
// physics diverged: "SCENE: BODY/JOINT: WHY (the physics diverged; check ...)".
std::string SimDivergenceMessage(const std::string& scene_path, const Simulation& sim);

}  // namespace tb
