// The "dmp_bed_bathing" replay driver: workflow B from a replay script. It
// learns the wipe DMPs from the demonstration and runs the four motions with
// BedBathingExecutor (compliance, avoid zones, reward, metrics); the run ends
// when the last motion finishes. The script's recording gets a
// "bed_bathing" stream (per recorded step: force, speed, compliance state),
// a "reward" event stream (10 Hz task steps) and the motion markers;
// summary.json's "driver" key holds the metrics table.
//
//   "driver": {"type": "dmp_bed_bathing", "tau": 2, "zones": "../zones/elbow_10cm.json",
//              "force_limit_N": 10, "compliance": true, "approach": true,
//              "forcing": "gaussian", "bases": 4, "orientation": "quaternion",
//              "align_demo": true, "demo": "...csv", "pairs": "...json"}
//
// Every key is optional. The arm pose is the scene's (sweep "scene" over
// bed_bathing and bed_bathing_flexed for both).
#pragma once

#include <memory>

#include "engine/runner/script.h"
#include "engine/workflows/bed_bathing/executor.h"

namespace tb {

// Registers "dmp_bed_bathing" with the replay driver registry (idempotent).
void RegisterBedBathingReplayDriver();

// Parses a driver block of that type (used by the registry).
std::unique_ptr<ReplayDriver> MakeBedBathingReplayDriver(const ScriptBlock& block);

}  // namespace tb
