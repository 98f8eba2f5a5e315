// A person's (or a robot's default) joint-angle recording for adaptive motion
// imitation: CSV with a header, first column `t` (s), one column per joint
// (rad), a sample every 22 ms (Taghavi et al.'s rate). Recordings at another uniform
// rate are resampled to 22 ms with a note; the default motion may also be a
// Fourier description (engine/motion/fourier.h JSON).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/csv.h"
#include "engine/motion/fourier.h"

namespace tb {

constexpr double kAmiSamplePeriod = 0.022;  // s, Taghavi et al., n.d.: "sent to the robot joint at the rate of 22 ms"

struct JointRecording {
  std::string source;               // file it came from (for messages)
  std::vector<std::string> joints;  // column names after t
  Eigen::MatrixXd angles;           // samples x joints (rad), first sample at t0
  double t0 = 0.0;                  // s, time of the first sample
  double sample_period_s = kAmiSamplePeriod;
  std::vector<std::string> notes;   // e.g. "resampled from 33.000 ms to 22 ms (..)"

  int samples() const { return static_cast<int>(angles.rows()); }
  int column(const std::string& name) const;  // -1 if absent
  // The column with the largest range (max - min); the first on ties.
  int widestColumn() const;
  // Index of `name`, or of widestColumn() when `name` is empty. Throws UserError
  // "SOURCE: --joint: no column 'x' (columns: a, b)" when absent.
  int resolveJoint(const std::string& name) const;
};

// Reads and validates a recording (see the header comment). Throws UserError
// naming the file and the line: a first column that is not `t`, no joint
// column, fewer than 2 samples, a `t` that does not increase ("line 7: t =
// 0.1 s is not after the previous sample (0.12 s)"), steps that differ from
// the median step by more than 5 % ("non-uniform"), values that are not
// angles in radians (|x| > 4 pi), and whatever ReadCsv refuses (NaN, text,
// ragged rows). A uniform rate other than `sample_period_s` (0.1 % tolerance)
// is linearly resampled onto it, with a note.
JointRecording LoadJointRecording(const std::string& path, double sample_period_s = kAmiSamplePeriod);
JointRecording JointRecordingFromCsv(const CsvTable& table, const std::string& source,
                                     double sample_period_s = kAmiSamplePeriod);

// Writes t, then the joints, through WriteCsvAtomic (9 significant digits: nanoradians).
void SaveJointRecording(const std::string& path, const JointRecording& recording);

// The robot's default motion: the samples (from the CSV, or the Fourier
// description sampled over its length) and the Fourier description if the
// file was one.
struct DefaultMotion {
  JointRecording samples;
  std::optional<FourierMotion> fourier;
};
// A file whose first non-blank character is '{' is a Fourier JSON; anything
// else is read as a recording CSV.
DefaultMotion LoadDefaultMotion(const std::string& path);

}  // namespace tb
