// A workflow-B session file: everything the DMP panel edits, so a session can
// be saved, reopened in the GUI and run from the command line
// (`teachbench dmp run --session FILE`) with the same result. The DMPs are
// relearned from the demonstration on load (learning is deterministic), so
// the file holds the inputs, not the weights:
//
//   {"format": "teachbench-dmp-session", "version": 1,
//    "scene": "bed_bathing" | "path/to/scene.json",
//    "demo": "bundled" | "path/to/demo.csv",
//    "strokes": {"descending": {"t0", "t_elbow", "t1"}, "ascending": {...}},
//    "learn": {"K": 100, "D": 20, "bases": 4, "width": 1, "forcing": "gaussian",
//              "orientation": "quaternion", "align_demo": true},
//    "tau": 2, "physics": "full" | "preview" (optional, default full),
//    "stepper": "auto" | "joint_space" | "ode" (optional, default auto),
//    "compliance": {"retreat": true, "approach": true, "force_limit_N": 10,
//                   "retreat_step_m": 0.005, "approach_step_m": 0.01},
//    "motions": [{"name", "segments": [{"stroke", "part", "start", "goal"}]}],
//    "zones": [{"part", "center", "normal", "radius_m", "strength"}]}
//
// Relative scene and demo paths are relative to the session file's folder.
#pragma once

#include <string>
#include <vector>

#include "engine/physics/stepper.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/compliance.h"
#include "engine/workflows/bed_bathing/physics.h"
#include "engine/workflows/bed_bathing/plan.h"

namespace tb {

inline constexpr int kBedBathingSessionVersion = 1;

struct BedBathingSession {
  std::string scene = "bed_bathing";  // bundled scene name or scene file the motions were made for
  std::string demo_path;            // "" = the bundled demonstration
  WipeStroke descending, ascending; // the demo's stroke times (s, demo clock)
  BedBathingPlanOptions plan;       // tau_scale, learn options, orientation, align_demo
  ComplianceSettings compliance;
  BedBathingPhysics physics = BedBathingPhysics::kFull;  // how `dmp run --session` simulates it
  Stepper stepper = Stepper::kAuto;                      // who steps it (WorldOptions::stepper)
  std::vector<WipeMotionSpec> motions;
  std::vector<AvoidZone> zones;
};

std::string BedBathingSessionToJson(const BedBathingSession& session);
// Throws UserError "SOURCE: KEY: what to fix"; relative demo paths are
// resolved against `base_dir` ("" leaves them as they are).
BedBathingSession BedBathingSessionFromJson(const std::string& text, const std::string& source,
                                            const std::string& base_dir = "");
void SaveBedBathingSession(const std::string& path, const BedBathingSession& session);  // atomic
BedBathingSession LoadBedBathingSession(const std::string& path);
// The session's demonstration: the bundled one, or its CSV with its stroke times.
WipeDemo LoadSessionDemo(const BedBathingSession& session);

}  // namespace tb
