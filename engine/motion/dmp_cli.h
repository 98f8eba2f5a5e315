// The work behind `teachbench dmp learn` and `teachbench dmp rollout`, as plain
// functions over option structs so the CLI layer only parses arguments.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/core/csv.h"
#include "engine/motion/dmp_io.h"

namespace tb {

// teachbench dmp learn DEMO.csv [--K 100] [--D 20] [--bases 4] [--width 1]
//   [--forcing gaussian|ros] [--orientation quaternion|components] --out DMP.json
// DEMO.csv: header row, first column `t` (s), then one column per dimension.
// If the other columns are exactly x, y, z, qw, qx, qy, qz (any order) the
// demo is a 7-D tool pose and a PoseDmp is learned; otherwise a plain N-D Dmp.
struct DmpLearnCliOptions {
  std::string demo_path;
  std::string out_path;
  double K = 100.0;
  std::optional<double> D;  // default 2 sqrt(K)
  int bases = 4;
  double width = 1.0;  // Gaussian width scale (MakeGaussianBases)
  std::string forcing = "gaussian";
  std::string orientation = "quaternion";
  std::string integrator = "euler";  // euler | semi_implicit
  bool overwrite = false;            // replace an existing --out
};
// Learns and saves; returns a one-line summary for the terminal. Throws
// UserError naming the file/option and what to fix.
std::string RunDmpLearn(const DmpLearnCliOptions& options);

// teachbench dmp rollout DMP.json [--start v,v,..] [--goal v,v,..] [--tau T]
//   [--dt DT] [--duration S] --out TRAJ.csv
// TRAJ.csv has the demo's layout (t, then the demo's columns), positions only.
struct DmpRolloutCliOptions {
  std::string dmp_path;
  std::string out_path;
  std::string start;  // "v,v,..." in the demo's column order; empty: learned
  std::string goal;
  std::optional<double> tau;       // s; default: learned
  std::optional<double> dt;        // s; default: the demo's sample period, else 0.001
  std::optional<double> duration;  // s; default: tau
  bool overwrite = false;          // replace an existing --out
};
std::string RunDmpRollout(const DmpRolloutCliOptions& options);

// The work of the two commands on data in memory (the Python API's
// Dmp.learn and Dmp.rollout call these; the commands add the files).
// LearnDmpFile: the DMP `dmp learn` writes, from `demo` (column 0 't' in s,
// then one column per dimension; x,y,z,qw,qx,qy,qz make a pose DMP) with the
// options' K, D, bases, width, forcing, orientation and integrator (its
// paths unused). `source` names the data in errors; `summary` (may be null)
// gets the first part of the command's line ("learned 3-D DMP, ...").
DmpFile LearnDmpFile(const CsvTable& demo, const DmpLearnCliOptions& options, const std::string& source,
                     std::string* summary = nullptr);
// What a rollout may change, in the file's column order (unset: as learned).
struct DmpRolloutRequest {
  std::optional<Eigen::VectorXd> start, goal;
  std::optional<double> tau, dt, duration;  // s
};
// `dmp rollout`'s table: column 0 t (s), then the file's columns; `used` (may
// be null) gets the options the rollout ran with. Throws UserError naming the
// option ("--tau", "--goal") as the command does.
Eigen::MatrixXd RolloutDmpTable(const DmpFile& file, const DmpRolloutRequest& request, const std::string& source,
                                DmpRolloutOptions* used = nullptr);
// "t" and the file's columns: the header of the rollout CSV.
std::vector<std::string> DmpRolloutHeader(const DmpFile& file);
// Significant digits of the rollout CSV's numbers.
inline constexpr int kDmpRolloutCsvDigits = 12;

// Parses "v,v,v" (spaces allowed). Throws UserError "OPTION: expected N
// comma-separated numbers (NAMES), got M" or "OPTION: value K: not a number 'x'".
// `names` (may be empty) lists what the values mean, e.g. "x,y,z,qw,qx,qy,qz".
Eigen::VectorXd ParseVectorOption(const std::string& text, int expected,
                                  const std::string& option, const std::string& names);

}  // namespace tb
