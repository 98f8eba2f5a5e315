// The work behind `teachbench ami ...` (the AMI workflow), as plain functions over
// option structs so app/cmd_ami.cc only parses arguments. Each returns the
// text to print (one JSON object with --json) and throws UserError naming the
// file and the line or key for bad input.
#pragma once

#include <functional>
#include <string>

#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/joint_recording.h"
#include "engine/workflows/ami/task.h"

namespace tb {

// ami fit REC.csv [--joint NAME] [--harmonics K] [--out FOURIER.json] --json
// -> {"w", "a0", "a", "b", "harmonics", "rms_residual", "joint", "cycles", "samples"}
struct AmiFitCliOptions {
  std::string recording, joint, out;
  int harmonics = 0;
  bool json = false;
};
std::string RunAmiFit(const AmiFitCliOptions& o);
// The same on a recording in memory (o.recording unused; rec.source names it).
std::string RunAmiFit(const AmiFitCliOptions& o, const JointRecording& rec);

// ami dtw A.csv B.csv [--column NAME[,NAME..]] [--cost abs|squared] [--window W] --json
// -> {"cost", "path_length", "local_cost", "window", "samples": [n, m]}; path_length is
// null past 50 M matrix cells (the path needs the whole matrix; the cost does not)
struct AmiDtwCliOptions {
  std::string a, b, column, cost = "abs";
  int window = -1;
  bool json = false;
};
std::string RunAmiDtw(const AmiDtwCliOptions& o);
// The same on the sequences in memory (samples x columns; o.a and o.b name
// them in errors, o.column unused).
std::string RunAmiDtw(const AmiDtwCliOptions& o, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
// A CSV's sequence as `ami dtw` reads it: its columns but a leading `t`
// (there must be one), or `column`'s (comma-separated names).
Eigen::MatrixXd AmiDtwColumns(const std::string& path, const std::string& column);

// ami adapt --default D --person P [--joint NAME] [--method fast|ddpg]
//   [--mode adaptive|instructor] [--rule RULE.json] [--json] [--out DIR]
//   [--scene S] [--person-arm right|left]   (for .skeleton inputs)
// -> {"alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted",
//     "decrease_percent", "curves" (ddpg), ...}
struct AmiAdaptCliOptions {
  std::string default_path, person_path, joint, method = "fast", mode = "adaptive", cost = "abs";
  std::string scene = "zeno_ami";  // the robot a .skeleton input is retargeted onto
  std::string person_arm;          // the skeleton's arm: right | left | "" = the robot arm's side
  double skeleton_trim_s = 0.0;    // seconds dropped at each end of a .skeleton clip
  std::string rule_path, out_dir;
  int harmonics = 0;
  EstimatorSettings settings;
  SafeRange range;
  bool json = false;
};
std::string RunAmiAdapt(const AmiAdaptCliOptions& o);
// The same on motions in memory (o.default_path and o.person_path name them in
// result.json; o.scene and the skeleton options unused). o.settings.on_episode,
// when set, is called after every DDPG episode.
std::string RunAmiAdapt(const AmiAdaptCliOptions& o, const DefaultMotion& default_motion, const JointRecording& person);

// ami replay --scene zeno_ami --default D --person P [--joint NAME] [--r-m -35]
//   [--seconds S] [--method ddpg|fast] [--json] [--out DIR]
// -> {"switches": [{"t", "episode", "reward", "alpha", "w"}], "rms_tracking_error_rad", ...}
// A built-in script over the "ami_replay" driver (task.h): --out is a recording.
struct AmiReplayCliOptions : AmiReplayRunOptions {
  bool json = false;
};
std::string RunAmiReplayCli(const AmiReplayCliOptions& o);

// ami generate --out DIR [--seed S]
struct AmiGenerateCliOptions {
  std::string out_dir;
  unsigned long long seed = 1;
};
std::string RunAmiGenerate(const AmiGenerateCliOptions& o);

// ami table --group slow|fast|weighted [--method fast] [--dir DIR] [--json]
// Per generated subject of DIR/subjects.json: the generator's factors, ours,
// the DTW costs and the % decrease beside the paper's (Tables 3-4).
struct AmiTableCliOptions {
  std::string group, method = "fast", dir, cost = "abs";
  EstimatorSettings settings;
  SafeRange range;
  bool json = false;
};
std::string RunAmiTable(const AmiTableCliOptions& o);

// ami sodtw REF.csv PERSON.csv [--joints a,b] [--weights range|k1,k2,..]
//   [--threshold 0.1] [--cost abs|squared] --json
// -> {"segments": [{"start", "length", "cost", "complete", "joint_costs"}], "cost", "weights": {..}, ..}
// The reference segment is REF's first cycle (round(2 pi / w) of its dominant
// joint, the one with the largest weight); the person's phase comes from a
// Fourier fit of the same joint of PERSON. "cost" is the mean of the complete
// segments (the open one's if none is complete).
struct AmiSodtwCliOptions {
  std::string reference, person, joints, weights = "range", cost = "abs";
  double threshold = 0.1;
  bool json = false;
};
std::string RunAmiSodtw(const AmiSodtwCliOptions& o);

// ami fuzzy --cost C --range R [--rules RULES.json] --json -> {"amplitude", "frequency", ..}
// C: the SODTW cost (the rule base divides it by its class average, "scale");
// R: the person's range of motion relative to the reference's (1 = same).
struct AmiFuzzyCliOptions {
  double cost = 0.0, range = 1.0;
  std::string rules;  // required here; the CLI defaults it to assets/ami/fuzzy_rules.json
  bool json = false;
};
std::string RunAmiFuzzy(const AmiFuzzyCliOptions& o);

}  // namespace tb

namespace tb {

// ami gru train --out MODEL [--subjects 1-10] [--epochs 150] [--seed S] [--batch B] [--lr LR]
//   [--hidden H] [--input-noise 0.3] [--json]: Multi-Joint AMI's GRU generator on the generated fist-bump
// training set (gru_generator.h). `progress(epoch, epochs, loss)` after each epoch.
// -> {"model", "epochs", "sequences", "final_loss", "loss": [..], "subjects": [..]}
struct AmiGruTrainCliOptions {
  std::string out, subjects = "1-10";
  int epochs = 150, batch = 32, hidden = 32;
  double lr = 3e-3;
  std::string lr_schedule = "cosine";  // cosine | constant | step (AmiGruTrainOptions)
  double input_noise = 0.3;            // AmiGruTrainOptions::input_noise
  unsigned long long seed = 1;
  bool json = false;
};
std::string RunAmiGruTrain(const AmiGruTrainCliOptions& o,
                           const std::function<void(int epoch, int epochs, double loss)>& progress = {});

// ami gru generate --model MODEL --inputs REC.csv|v1,v2,.. --out REF.csv
//   [--amplitude A] [--frequency F] [--samples 180] [--json]
// --inputs: a recording (its input vector is computed) or the 3 J + 1 raw
// values; the factors are applied to it as the fuzzy engine's would be.
// -> {"out", "inputs": [..], "samples", "joints"}
struct AmiGruGenerateCliOptions {
  std::string model, inputs, out;
  double amplitude = 1.0, frequency = 1.0;
  int samples = 180;
  bool json = false;
};
std::string RunAmiGruGenerate(const AmiGruGenerateCliOptions& o);

// ami gru table --model MODEL [--subjects 11-15] --json: Multi-Joint AMI, n.d., Table III
// -> {"rows": [{"variation", "amplitude", "frequency", "rmse": [first, second], "paper": [..]}],
//     "joints": [first, second], "subjects": [..]}
struct AmiGruTableCliOptions {
  std::string model, subjects = "11-15";
  bool json = false;
};
std::string RunAmiGruTable(const AmiGruTableCliOptions& o);

// ami costs [--json]: Multi-Joint AMI, n.d., Table II on the generated fist-bump subjects:
// the mean and standard deviation of the multi-joint SODTW cost per speed mode.
// -> {"modes": [{"mode", "mean", "std", "paper_mean", "paper_std", "subjects"}], "weights": {..}}
struct AmiCostsCliOptions {
  unsigned long long seed = 1;
  bool json = false;
};
std::string RunAmiCosts(const AmiCostsCliOptions& o);

}  // namespace tb

#include "engine/workflows/ami/multijoint_task.h"

namespace tb {

// ami multijoint --scene zeno_ami --model MODEL --person P [--default D] [--rules R]
//   [--class-average C] [--patience K] [--seconds S] [--json] [--out DIR]
// A built-in script over the "ami_multijoint" driver (multijoint_task.h).
// -> the task's summary: {"segments": [..], "references", "final": {"amplitude", "frequency"}, ..}
struct AmiMultiJointCliOptions : AmiMultiJointRunOptions {
  bool json = false;
};
std::string RunAmiMultiJointCli(const AmiMultiJointCliOptions& o);

// ami fist-bump --out DIR [--seed S]: the generated fist bump as CSVs:
// reference_{slow,normal,fast}.csv and subject_NN_{slow,normal,fast}.csv
// (300 samples of 22 ms), plus fist_bump.json (teachbench-ami-fist-bump v1).
struct AmiFistBumpCliOptions {
  std::string out_dir;
  unsigned long long seed = 1;
};
std::string RunAmiFistBump(const AmiFistBumpCliOptions& o);

}  // namespace tb
