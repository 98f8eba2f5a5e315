// The work behind `teachbench ami ...` (workflow C), as plain functions over
// option structs so app/cmd_ami.cc only parses arguments. Each returns the
// text to print (one JSON object with --json) and throws UserError naming the
// file and the line or key for bad input.
#pragma once

#include <string>

#include "engine/workflows/ami/estimator.h"

namespace tb {

// ami fit REC.csv [--joint NAME] [--harmonics K] [--out FOURIER.json] --json
// -> {"w", "a0", "a", "b", "harmonics", "rms_residual", "joint", "cycles", "samples"}
struct AmiFitCliOptions {
  std::string recording, joint, out;
  int harmonics = 0;
  bool json = false;
};
std::string RunAmiFit(const AmiFitCliOptions& o);

// ami dtw A.csv B.csv [--column NAME[,NAME..]] [--cost abs|squared] [--window W] --json
// -> {"cost", "path_length", "local_cost", "window", "samples": [n, m]}; path_length is
// null past 50 M matrix cells (the path needs the whole matrix; the cost does not)
struct AmiDtwCliOptions {
  std::string a, b, column, cost = "abs";
  int window = -1;
  bool json = false;
};
std::string RunAmiDtw(const AmiDtwCliOptions& o);

// ami adapt --default D --person P [--joint NAME] [--method fast|ddpg]
//   [--mode adaptive|instructor] [--rule RULE.json] [--json] [--out DIR]
// -> {"alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted",
//     "decrease_percent", "curves" (ddpg), ...}
struct AmiAdaptCliOptions {
  std::string default_path, person_path, joint, method = "fast", mode = "adaptive", cost = "abs";
  std::string rule_path, out_dir;
  int harmonics = 0;
  EstimatorSettings settings;
  SafeRange range;
  bool json = false;
};
std::string RunAmiAdapt(const AmiAdaptCliOptions& o);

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
