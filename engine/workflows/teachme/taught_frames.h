// Taught-frame files: the dataset a teacher made, one row per confirmed frame,
//
//   # teachbench taught frames, version 1          (optional comment lines)
//   clip,frame,LShoulderPitch,...,RWristYaw
//   clips/wave_s201.skeleton,12,0.31,...
//
// `clip` is a skeleton file (a path relative to the CSV's folder, or absolute),
// `frame` the 0-based frame index in that file (a kept frame), then the
// teacher's 10 NAO joint angles (rad, TeachMe order). `teachme finetune` runs
// phase 3 on it; the teaching GUI exports it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/workflows/teachme/datasets.h"

namespace tb {

inline constexpr int kTaughtCsvVersion = 1;

struct TaughtRow {
  std::string clip;       // as written in the file
  std::string clip_path;  // resolved against the CSV's folder
  int frame = 0;
  Eigen::VectorXd q;      // 10 joints, rad
  int line = 0;           // 1-based line in the file
};

// Reads a taught-frame CSV. UserError "PATH: line N: ..." for a wrong header,
// a row with another number of values, a frame that is not a whole number
// >= 0, a joint value that is not a finite number, or a newer version comment.
std::vector<TaughtRow> ReadTaughtCsv(const std::string& path);
// The same for the file's text (`path` names it and is the base of relative clips).
std::vector<TaughtRow> ParseTaughtCsv(std::string text, const std::string& path);

// The frames the rows name, calibrated, with the rows' poses as teacher poses
// (each clip read once). UserError "CSV: line N: ..." naming the row when its
// clip cannot be read, has no such frame, or the frame was dropped by the
// filter or cannot be calibrated.
SkeletonFrameSet LoadTaughtFrames(const std::string& csv_path, const std::vector<TaughtRow>& rows);

// Writes rows (clip as given, frame, 10 joints) with the version comment, atomically.
void WriteTaughtCsv(const std::string& path, const std::vector<TaughtRow>& rows);

}  // namespace tb
