#include "engine/motion/dmp_cli.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/motion/dmp.h"
#include "engine/motion/dmp_io.h"
#include "engine/motion/dmp_pose.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace {
// "1e+20", not std::to_string's "100000000000000000000.000000"
std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}
}  // namespace
namespace {

constexpr std::array<const char*, 7> kPoseNames = {"x", "y", "z", "qw", "qx", "qy", "qz"};
constexpr Eigen::Index kMaxRolloutSamples = 10'000'000;

// For each of `columns`, its index in x,y,z,qw,qx,qy,qz; empty if they are
// not exactly those 7 names.
std::vector<int> poseOrder(const std::vector<std::string>& columns) {
  if (columns.size() != kPoseNames.size()) return {};
  std::vector<int> order;
  std::array<bool, 7> seen{};
  for (const std::string& c : columns) {
    int found = -1;
    for (size_t i = 0; i < kPoseNames.size(); ++i) {
      if (c == kPoseNames[i]) found = static_cast<int>(i);
    }
    if (found < 0 || seen[found]) return {};
    seen[found] = true;
    order.push_back(found);
  }
  return order;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

void RefuseExisting(const std::string& path, bool overwrite) {
  if (!overwrite && Exists(path))
    ThrowUserError(path, "", "exists; choose another --out or add --overwrite");
}

void requirePositive(double v, const std::string& option) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    ThrowUserError(option, "", "must be a positive number, got " + std::to_string(v));
  }
}

std::string trimmed(const std::string& s) {
  size_t b = s.find_first_not_of(" \t");
  size_t e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

Eigen::VectorXd ParseVectorOption(const std::string& text, int expected,
                                  const std::string& option, const std::string& names) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t comma = text.find(',', start);
    parts.push_back(trimmed(text.substr(start, comma == std::string::npos ? std::string::npos
                                                                          : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (static_cast<int>(parts.size()) != expected) {
    std::string what = "expected " + std::to_string(expected) + " comma-separated numbers";
    if (!names.empty()) what += " (" + names + ")";
    ThrowUserError(option, "", what + ", got " + std::to_string(parts.size()));
  }
  Eigen::VectorXd v(expected);
  for (int i = 0; i < expected; ++i) {
    const char* b = parts[i].c_str();
    char* e = nullptr;
    v[i] = std::strtod(b, &e);
    if (parts[i].empty() || e != b + parts[i].size() || !std::isfinite(v[i])) {
      ThrowUserError(option, "value " + std::to_string(i + 1),
                     "not a number '" + parts[i] + "'");
    }
  }
  return v;
}

namespace {

// The checked learning options of `o` (the demo and output paths aside).
DmpLearnOptions CheckedLearnOptions(const DmpLearnCliOptions& o, const std::string& source) {
  DmpLearnOptions lo;
  requirePositive(o.K, "--K");
  lo.K = o.K;
  if (o.D.has_value()) {
    if (!(*o.D >= 0.0) || !std::isfinite(*o.D)) {
      ThrowUserError("--D", "", "must be a number >= 0, got " + std::to_string(*o.D));
    }
    lo.D = *o.D;
  }
  lo.forcing = ParseForcingMode(o.forcing, "--forcing", "");
  ParseOrientationMode(o.orientation, "--orientation", "");
  if (o.integrator == "euler") lo.integrator = DmpIntegrator::kEuler;
  else if (o.integrator == "semi_implicit") lo.integrator = DmpIntegrator::kSemiImplicitEuler;
  else ThrowUserError("--integrator", "", "expected euler or semi_implicit, got '" + o.integrator + "'");
  if (o.bases < 1) ThrowUserError("--bases", "", "need at least 1, got " + std::to_string(o.bases));
  if (o.bases > kMaxDmpBases)
    ThrowUserError("--bases", "", "at most " + std::to_string(kMaxDmpBases) + ", got " + std::to_string(o.bases));
  if (o.K > 1e6) ThrowUserError("--K", "", "must be at most 1e6, got " + ShortNumber(o.K));
  if (o.width > 100) ThrowUserError("--width", "", "must be at most 100, got " + ShortNumber(o.width));
  lo.bases = o.bases;
  requirePositive(o.width, "--width");
  lo.width_scale = o.width;
  lo.source = source;
  return lo;
}

// The rollout options of `r` for `file`, checked; `order` gets a pose DMP's
// column order.
DmpRolloutOptions CheckedRolloutOptions(const DmpFile& file, const DmpRolloutRequest& r, const std::string& source,
                                        std::vector<int>& order) {
  const int dims = file.outputDims();
  const std::string names = joinNames(file.columns);
  DmpRolloutOptions ro;
  if (file.isPose()) {
    order = poseOrder(file.columns);
    if (order.empty()) {
      ThrowUserError(source, "columns", "a pose DMP needs columns x,y,z,qw,qx,qy,qz");
    }
  }
  auto toModelOrder = [&](const Eigen::VectorXd& v, const std::string& option) {
    if (v.size() != dims)
      ThrowUserError(option, "", "expected " + std::to_string(dims) + " numbers (" + names + "), got " +
                                     std::to_string(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) ThrowUserError(option, "value " + std::to_string(i + 1), "not a finite number");
    if (!file.isPose()) return v;
    Eigen::VectorXd out(7);
    for (int c = 0; c < 7; ++c) out[order[c]] = v[c];
    if (!(out.tail<4>().norm() > 1e-9)) {
      ThrowUserError(option, "", "the quaternion (qw,qx,qy,qz) has zero norm");
    }
    return out;
  };
  if (r.start) ro.start = toModelOrder(*r.start, "--start");
  if (r.goal) ro.goal = toModelOrder(*r.goal, "--goal");
  return ro;
}

void FinishRolloutOptions(const DmpFile& file, const DmpRolloutRequest& r, DmpRolloutOptions& ro) {
  const double learned_tau = file.isPose() ? file.pose().tau() : file.dmp().tau();
  if (r.tau) requirePositive(*r.tau, "--tau");
  if (r.tau && *r.tau > kMaxDmpTau_s)
    ThrowUserError("--tau", "", "must be at most " + std::to_string(int(kMaxDmpTau_s)) + " s, got " + ShortNumber(*r.tau));
  ro.tau = r.tau.value_or(learned_tau);
  if (r.dt) requirePositive(*r.dt, "--dt");
  ro.dt = r.dt.value_or(file.demo_dt > 0.0 ? file.demo_dt : 0.001);
  if (r.duration) requirePositive(*r.duration, "--duration");
  if (r.duration && *r.duration > kMaxRolloutDuration_s)
    ThrowUserError("--duration", "", "must be at most " + std::to_string(int(kMaxRolloutDuration_s)) + " s, got " +
                                         ShortNumber(*r.duration));
  if (!r.duration && ro.tau > kMaxRolloutDuration_s)
    ThrowUserError("--tau", "", "must be at most " + std::to_string(int(kMaxRolloutDuration_s)) + " s");
  ro.duration = r.duration.value_or(ro.tau);
  const Eigen::Index n = rolloutSampleCount(ro.duration, ro.dt);
  if (n > kMaxRolloutSamples) {
    ThrowUserError("--dt", "", "too small for a " + std::to_string(ro.duration) + " s rollout (" +
                                   std::to_string(n) + " samples; the limit is " +
                                   std::to_string(kMaxRolloutSamples) + ")");
  }
}

}  // namespace

DmpFile LearnDmpFile(const CsvTable& table, const DmpLearnCliOptions& o, const std::string& source,
                     std::string* summary) {
  const DmpLearnOptions lo = CheckedLearnOptions(o, source);
  const OrientationMode orientation = ParseOrientationMode(o.orientation, "--orientation", "");
  if (table.names.empty() || table.names[0] != "t") {
    ThrowUserError(source, "line 1, column 1",
                   "first column must be 't' (time in seconds), got '" +
                       (table.names.empty() ? std::string() : table.names[0]) + "'");
  }
  if (table.names.size() < 2) {
    ThrowUserError(source, "line 1", "need at least one column after 't'");
  }
  const Eigen::Index n = table.data.rows();
  if (n < 2) {
    ThrowUserError(source, "", "need at least 2 data rows, got " + std::to_string(n));
  }
  // a file's line, or the row of data in memory (no lines)
  auto row = [&table](Eigen::Index k) {
    return size_t(k) < table.row_lines.size() ? "line " + std::to_string(table.row_lines[size_t(k)])
                                                 : "row " + std::to_string(k);
  };
  if (!table.data.allFinite()) {
    for (Eigen::Index k = 0; k < n; ++k)
      for (Eigen::Index c = 0; c < table.data.cols(); ++c)
        if (!std::isfinite(table.data(k, c)))
          ThrowUserError(source, row(k) + ", column " + std::to_string(c + 1) + " ('" + table.names[size_t(c)] + "')",
                         "not a finite number");
  }
  for (Eigen::Index k = 1; k < n; ++k) {
    if (!(table.data(k, 0) > table.data(k - 1, 0))) {
      char what[128];
      std::snprintf(what, sizeof(what), "times must increase strictly (t=%g after t=%g)",
                    table.data(k, 0), table.data(k - 1, 0));
      ThrowUserError(source, row(k) + ", column 1 ('t')", what);
    }
  }
  DmpFile file;
  file.columns.assign(table.names.begin() + 1, table.names.end());
  const Eigen::Index dims = static_cast<Eigen::Index>(file.columns.size());
  Trajectory demo;
  demo.times = table.data.col(0);
  demo.positions = table.data.rightCols(dims);
  const double duration = demo.times[n - 1] - demo.times[0];
  file.demo_dt = duration / static_cast<double>(n - 1);

  const std::vector<int> order = poseOrder(file.columns);
  std::string kind;
  if (!order.empty()) {
    Trajectory pose{demo.times, Eigen::MatrixXd(n, 7)};
    for (int c = 0; c < 7; ++c) pose.positions.col(order[c]) = demo.positions.col(c);
    file.model = LearnPoseDmp(pose, lo, orientation);
    kind = std::string("7-D pose DMP (") + orientationModeName(orientation) + " orientation)";
  } else {
    file.model = LearnDmp(demo, lo);
    kind = std::to_string(dims) + "-D DMP";
  }
  // huge values or samples too close in time give non-finite weights: refuse
  // them here, not when the file is rolled out later
  {
    DmpRolloutOptions check;
    check.dt = file.demo_dt;
    const Trajectory t = file.isPose() ? file.pose().rollout(check) : file.dmp().rollout(check);
    if (!t.positions.allFinite())
      ThrowUserError(source, "",
                     "the learned DMP is not finite (values too large or samples too close in time); rescale the "
                     "demonstration or resample it");
  }
  if (summary) {
    char buf[512];
    const std::string forcing = lo.forcing == ForcingMode::kGaussian
                                    ? "gaussian forcing, " + std::to_string(lo.bases) + " bases"
                                    : std::string("ros forcing (bases ignored)");
    std::snprintf(buf, sizeof(buf), "learned %s, %s, from %ld samples over %g s", kind.c_str(), forcing.c_str(),
                  static_cast<long>(n), duration);
    *summary = buf;
  }
  return file;
}

std::string RunDmpLearn(const DmpLearnCliOptions& o) {
  CheckedLearnOptions(o, o.demo_path);  // bad options before the files
  RefuseExisting(o.out_path, o.overwrite);
  const CsvTable table = ReadCsv(o.demo_path);
  std::string summary;
  const DmpFile file = LearnDmpFile(table, o, o.demo_path, &summary);
  SaveDmpFile(o.out_path, file);
  return summary + " -> " + o.out_path;
}

std::vector<std::string> DmpRolloutHeader(const DmpFile& file) {
  std::vector<std::string> header{"t"};
  header.insert(header.end(), file.columns.begin(), file.columns.end());
  return header;
}

Eigen::MatrixXd RolloutDmpTable(const DmpFile& file, const DmpRolloutRequest& r, const std::string& source,
                                DmpRolloutOptions* used) {
  std::vector<int> order;
  DmpRolloutOptions ro = CheckedRolloutOptions(file, r, source, order);
  FinishRolloutOptions(file, r, ro);
  const int dims = file.outputDims();
  const Trajectory traj = file.isPose() ? file.pose().rollout(ro) : file.dmp().rollout(ro);
  Eigen::MatrixXd table(traj.samples(), dims + 1);
  table.col(0) = traj.times;
  for (int c = 0; c < dims; ++c) {
    table.col(c + 1) = traj.positions.col(file.isPose() ? order[c] : c);
  }
  if (used) *used = ro;
  return table;
}

std::string RunDmpRollout(const DmpRolloutCliOptions& o) {
  const DmpFile file = LoadDmpFile(o.dmp_path);
  const int dims = file.outputDims();
  const std::string names = joinNames(file.columns);
  DmpRolloutRequest r;
  if (!o.start.empty()) r.start = ParseVectorOption(o.start, dims, "--start", names);
  if (!o.goal.empty()) r.goal = ParseVectorOption(o.goal, dims, "--goal", names);
  {
    std::vector<int> order;
    CheckedRolloutOptions(file, r, o.dmp_path, order);  // bad start/goal before the output
  }
  RefuseExisting(o.out_path, o.overwrite);
  r.tau = o.tau;
  r.dt = o.dt;
  r.duration = o.duration;
  DmpRolloutOptions ro;
  const Eigen::MatrixXd table = RolloutDmpTable(file, r, o.dmp_path, &ro);
  WriteCsvAtomic(o.out_path, DmpRolloutHeader(file), table, kDmpRolloutCsvDigits);
  char buf[512];
  std::snprintf(buf, sizeof(buf), "wrote %ld samples (tau %g s, dt %g s, %g s) -> %s",
                static_cast<long>(table.rows()), ro.tau, ro.dt, table(table.rows() - 1, 0),
                o.out_path.c_str());
  return buf;
}

}  // namespace tb
