// Versioned JSON files for learned DMPs (plain N-D or 7-D pose), holding every
// parameter needed to replay them: gains, alpha, tau, start, goal, forcing mode
// with its bases and weights or its ROS target table, orientation mode.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "engine/motion/dmp.h"
#include "engine/motion/dmp_pose.h"

namespace tb {

// Current file version; loaders reject newer ones.
constexpr int kDmpFileVersion = 1;

// The contents of a DMP file.
struct DmpFile {
  std::vector<std::string> columns;  // CSV column names after "t" (one per output value)
  double demo_dt = 0.0;              // s, mean sample period of the demonstration (0: unknown)
  std::variant<Dmp, PoseDmp> model;

  bool isPose() const { return std::holds_alternative<PoseDmp>(model); }
  const Dmp& dmp() const { return std::get<Dmp>(model); }
  const PoseDmp& pose() const { return std::get<PoseDmp>(model); }
  int outputDims() const { return isPose() ? 7 : dmp().dims(); }
};

// Serialises to JSON text ({"format": "teachbench-dmp", "version": 1, ...}).
std::string DmpFileToJson(const DmpFile& file);
// Parses JSON text; `source` names it in errors. Throws UserError
// "SOURCE: KEY: what to fix" (e.g. "dmp.json: position.forcing.weights[1]:
// expected 4 numbers, got 3") or "SOURCE: line L, column C: invalid JSON: ...".
DmpFile DmpFileFromJson(const std::string& text, const std::string& source);

// File versions (atomic write; UserError naming the path on failure).
void SaveDmpFile(const std::string& path, const DmpFile& file);
DmpFile LoadDmpFile(const std::string& path);

}  // namespace tb
