#include "engine/workflows/ami/joint_recording.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxAngle = 4.0 * kPi;  // rad; larger values are not joint angles (degrees?)
constexpr double kUniformTolerance = 0.05;  // relative deviation of a step from the median step
constexpr double kRateTolerance = 1e-3;     // relative: closer than this to 22 ms is 22 ms

// A file's line, or the row of a table made in memory (no lines).
std::string Line(const CsvTable& t, Eigen::Index row) {
  if (static_cast<size_t>(row) >= t.row_lines.size()) return "row " + std::to_string(row);
  return "line " + std::to_string(t.row_lines[static_cast<size_t>(row)]);
}

std::string Ms(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", s * 1e3);
  return buf;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

int JointRecording::column(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i] == name) return static_cast<int>(i);
  return -1;
}

int JointRecording::widestColumn() const {
  int best = 0;
  double best_range = -1.0;
  for (Eigen::Index c = 0; c < angles.cols(); ++c) {
    const double r = angles.rows() ? angles.col(c).maxCoeff() - angles.col(c).minCoeff() : 0.0;
    if (r > best_range) {
      best_range = r;
      best = static_cast<int>(c);
    }
  }
  return best;
}

int JointRecording::resolveJoint(const std::string& name) const {
  if (name.empty()) return widestColumn();
  const int c = column(name);
  if (c < 0) ThrowUserError(source, "--joint", "no column '" + name + "' (columns: " + Join(joints) + ")");
  return c;
}

JointRecording JointRecordingFromCsv(const CsvTable& table, const std::string& source, double period) {
  JointRecording rec;
  rec.source = source;
  if (table.names.empty() || table.names[0] != "t") {
    ThrowUserError(source, "line 1, column 1",
                   "the first column must be 't' (seconds), got '" + (table.names.empty() ? "" : table.names[0]) + "'");
  }
  if (table.names.size() < 2) ThrowUserError(source, "line 1", "no joint columns after 't' (one column per joint, rad)");
  const Eigen::Index n = table.data.rows();
  if (n < 2) {
    ThrowUserError(source, "", std::to_string(n) + " samples; a recording needs at least 2 (one every " +
                                   Ms(period) + ")");
  }
  rec.joints.assign(table.names.begin() + 1, table.names.end());
  const Eigen::VectorXd t = table.data.col(0);
  for (Eigen::Index r = 0; r < n; ++r) {
    if (std::abs(t[r]) > 1e9) ThrowUserError(source, Line(table, r) + ", column 1 ('t')", "time out of range");
    for (Eigen::Index c = 1; c < table.data.cols(); ++c) {
      const double v = table.data(r, c);
      if (std::abs(v) > kMaxAngle) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "%g is not a joint angle in radians (|angle| > 4 pi); degrees?", v);
        ThrowUserError(source,
                       Line(table, r) + ", column " + std::to_string(c + 1) + " ('" + table.names[c] + "')", buf);
      }
    }
    if (r > 0 && !(t[r] > t[r - 1])) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "t = %.6g s is not after the previous sample (%.6g s); t must increase", t[r],
                    t[r - 1]);
      ThrowUserError(source, Line(table, r), buf);
    }
  }
  std::vector<double> steps(static_cast<size_t>(n - 1));
  for (Eigen::Index r = 1; r < n; ++r) steps[static_cast<size_t>(r - 1)] = t[r] - t[r - 1];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (Eigen::Index r = 1; r < n; ++r) {
    const double s = steps[static_cast<size_t>(r - 1)];
    if (std::abs(s - median) > kUniformTolerance * median) {
      ThrowUserError(source, Line(table, r),
                     "non-uniform samples: a step of " + Ms(s) + " against the usual " + Ms(median) +
                         " (steps must agree within 5 %)");
    }
  }
  rec.t0 = t[0];
  rec.sample_period_s = period;
  const double dt = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  const Eigen::MatrixXd values = table.data.rightCols(table.data.cols() - 1);
  if (std::abs(dt - period) <= kRateTolerance * period) {
    rec.angles = values;
    return rec;
  }
  // Linear interpolation onto t0 + k * period, to at most kMaxResampled samples
  // (a 2-row file spanning 10^6 s asked for 4.5e7 rows)
  constexpr double kMaxResampled = 1e6;
  if ((t[n - 1] - t[0]) / period > kMaxResampled)
    ThrowUserError(source, Line(table, n - 1) + ", column 1 ('t')",
                   "the recording spans " + std::to_string(t[n - 1] - t[0]) + " s, more than 10^6 samples of " +
                       Ms(period) + "; cut it or fix its times");
  const Eigen::Index m = static_cast<Eigen::Index>(std::floor((t[n - 1] - t[0]) / period + 1e-9)) + 1;
  rec.angles.resize(m, values.cols());
  Eigen::Index seg = 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const double tk = t[0] + static_cast<double>(k) * period;
    while (seg + 2 < n && t[seg + 1] < tk) ++seg;
    const double u = std::clamp((tk - t[seg]) / (t[seg + 1] - t[seg]), 0.0, 1.0);
    rec.angles.row(k) = (1.0 - u) * values.row(seg) + u * values.row(seg + 1);
  }
  rec.notes.push_back("resampled from " + Ms(dt) + " to " + Ms(period) + " (" + std::to_string(n) + " -> " +
                      std::to_string(m) + " samples)");
  return rec;
}

JointRecording LoadJointRecording(const std::string& path, double period) {
  return JointRecordingFromCsv(ReadCsv(path), path, period);
}

void SaveJointRecording(const std::string& path, const JointRecording& rec) {
  std::vector<std::string> names = {"t"};
  names.insert(names.end(), rec.joints.begin(), rec.joints.end());
  Eigen::MatrixXd m(rec.angles.rows(), rec.angles.cols() + 1);
  for (Eigen::Index r = 0; r < m.rows(); ++r) m(r, 0) = rec.t0 + static_cast<double>(r) * rec.sample_period_s;
  m.rightCols(rec.angles.cols()) = rec.angles;
  WriteCsvAtomic(path, names, m, 9);
}

DefaultMotion LoadDefaultMotion(const std::string& path) {
  const std::string text = ReadFile(path);
  const size_t first = text.find_first_not_of(" \t\r\n\xEF\xBB\xBF");
  DefaultMotion d;
  if (first != std::string::npos && text[first] == '{') {
    FourierMotion f = FourierMotionFromJson(text, path);
    d.samples.source = path;
    if (std::abs(f.sample_period_s - kAmiSamplePeriod) > kRateTolerance * kAmiSamplePeriod) {
      // Frequencies are per sample: rescale them to 22 ms samples.
      const double scale = kAmiSamplePeriod / f.sample_period_s;
      const int before = f.sampleCount();
      for (FourierJoint& j : f.joints) j.series.w *= scale;
      for (const FourierJoint& j : f.joints) {
        if (j.series.w * j.series.harmonics() >= kPi) {
          ThrowUserError(path, "sample_period_s", "at 22 ms samples joint '" + j.name +
                                                      "' has harmonics above the Nyquist frequency");
        }
      }
      if (f.samples > 0) f.samples = static_cast<int>(std::lround(f.samples / scale));
      d.samples.notes.push_back("Fourier description rescaled from " + Ms(f.sample_period_s) + " to " +
                                Ms(kAmiSamplePeriod) + " samples (" + std::to_string(before) + " -> " +
                                std::to_string(f.sampleCount()) + " samples)");
      f.sample_period_s = kAmiSamplePeriod;
    }
    for (const FourierJoint& j : f.joints) d.samples.joints.push_back(j.name);
    d.samples.angles = f.sample();
    d.samples.sample_period_s = f.sample_period_s;
    d.fourier = std::move(f);
    return d;
  }
  d.samples = JointRecordingFromCsv(ParseCsv(text, path), path);
  return d;
}

}  // namespace tb
