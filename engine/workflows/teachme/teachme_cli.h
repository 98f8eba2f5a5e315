// The work behind `teachbench teachme pretrain|finetune|teach|evaluate`
// (the TeachMe workflow), as plain functions over option structs so app/cmd_teachme.cc
// only parses arguments and prints. Each returns one JSON object text and
// throws UserError naming the file and the line or key for bad input. Model
// folders are written atomically; existing outputs are refused unless
// `overwrite`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/teachme/phases.h"
#include "engine/workflows/teachme/rewards.h"
#include "engine/workflows/teachme/task.h"

namespace tb {

// teachme score --skeleton FILE --frame F --q JSON: L_p2 (TeachMe, n.d., eq. 2)
// of the NAO arm pose `q` (kNaoArmJointNames order, rad) against kept frame F
// (0-based in the file) of the clip, calibrated. Throws UserError "FILE:
// frame F: ..." for a frame the file lacks, the filter dropped or that cannot
// be calibrated.
Lp2Result RunTeachMeScore(const std::string& skeleton_path, int frame, const Eigen::VectorXd& q);
// The same on a clip already read (`skeleton_path` names it in errors).
Lp2Result RunTeachMeScore(const SkeletonClip& clip, const std::string& skeleton_path, int frame, const Eigen::VectorXd& q);
// -> {"L_p2", "delta_rad": {segment: rad}, "clamped_joints": [..], "degenerate_segments": [..]}, indented by 2.
std::string TeachMeScoreJson(const Lp2Result& result);

// What the commands report while they run: a stage, the fraction of it done and,
// now and then, a line (losses, rewards).
using TeachMeProgress = std::function<void(const std::string& stage, double fraction, const std::string& line)>;

// teachme pretrain --out MODELS [--frames 500000] [--seed S] [--eval-frames 1000] [--overwrite]
// -> {"models", "frames", "seed", "seconds", "phase1": {...}, "phase2": {...},
//     "evaluation": {...}} (the evaluation, on held-out generated frames, also
// goes into the manifest's "metrics")
struct TeachMePretrainCliOptions {
  std::string out;
  long frames = 500000;
  std::uint64_t seed = 1;
  int eval_frames = 1000;  // per class; 0: none
  bool overwrite = false;
};
std::string RunTeachMePretrain(const TeachMePretrainCliOptions& o, const TeachMeProgress& progress = {});

// teachme finetune --models MODELS --taught TAUGHT.csv --out MODELS2
//   [--update-every 64] [--actions-per-frame 16] [--eval-frames 1000] [--seed S]
//   [--policy-script ACTOR.pt] [--overwrite]
// Phase 3 on the CSV's frames in file order, one update per batch (a last
// partial batch too). -> {"models", "frames_taught", "updates": [...]}
struct TeachMeFinetuneCliOptions {
  std::string models, taught, out, policy_script;
  int update_every = kPhase3Batch;
  int actions_per_frame = kPhase3ActionsPerFrame;
  int eval_frames = 1000;  // per class of the generated evaluation set; 0: none
  std::uint64_t seed = 1;
  bool overwrite = false;
};
std::string RunTeachMeFinetune(const TeachMeFinetuneCliOptions& o, const TeachMeProgress& progress = {});

// teachme teach --models MODELS --teacher generated --frames 1024
//   [--update-every 64] [--out MODELS2] [--record DIR] [--eval-frames 5000] ...
// -> {"updates": [{"taught", "L_p2", "L_p3", "teacher_error_rad",
//     "wrist_yaw_error_rad", ...}, ...], "models_out", "recording"}; with
// `record` the session runs as the built-in script in the nao_teaching scene
// (the TeachMeTask, physics and recording), otherwise without a simulation:
// the same table either way.
struct TeachMeTeachCliOptions {
  TeachMeTeachConfig config;  // models_out = --out
  std::string record_dir;
  std::string scene = "nao_teaching";
};
std::string RunTeachMeTeach(const TeachMeTeachCliOptions& o, const TeachMeProgress& progress = {});

// teachme evaluate --models MODELS [--clips A.skeleton,B.skeleton] [--eval-frames 5000] [--seed S]
// -> {"models", "phase", "frames_taught", "evaluation": {...}} on the generated
// held-out set, or {"clips": [{"file", "frames", "L_p2", ...}], "evaluation"}
// on the named skeleton files (L_p2 only: files have no teacher poses).
struct TeachMeEvaluateCliOptions {
  std::string models;
  std::vector<std::string> clips;
  int eval_frames = 5000;
  std::uint64_t seed = 1;
};
std::string RunTeachMeEvaluate(const TeachMeEvaluateCliOptions& o, const TeachMeProgress& progress = {});

}  // namespace tb
