#include "engine/workflows/teachme/taught_frames.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/nao_arm.h"

namespace tb {

namespace fs = std::filesystem;

namespace {

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  size_t a = 0;
  while (a < s.size() && (s[a] == ' ' || s[a] == '\t')) ++a;
  s = s.substr(a);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::vector<std::string> Header() {
  std::vector<std::string> h{"clip", "frame"};
  for (const char* n : kNaoArmJointNames) h.emplace_back(n);
  return h;
}

std::string HeaderText() {
  std::string s;
  for (const std::string& n : Header()) s += (s.empty() ? "" : ",") + n;
  return s;
}

}  // namespace

std::vector<TaughtRow> ReadTaughtCsv(const std::string& path) { return ParseTaughtCsv(ReadFile(path), path); }

std::vector<TaughtRow> ParseTaughtCsv(std::string text, const std::string& path) {
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  const fs::path folder = fs::path(path).parent_path();
  std::vector<TaughtRow> rows;
  bool header_seen = false;
  int line_no = 0;
  size_t pos = 0;
  const std::vector<std::string> header = Header();
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    const std::string place = "line " + std::to_string(line_no);
    if (line.empty()) continue;
    if (line[0] == '#') {
      int version = 0;
      if (std::sscanf(line.c_str(), "# teachbench taught frames, version %d", &version) == 1 &&
          version > kTaughtCsvVersion)
        ThrowUserError(path, place,
                       "taught-frame file version " + std::to_string(version) +
                           " is newer than this teachbench reads (" + std::to_string(kTaughtCsvVersion) + ")");
      continue;
    }
    const std::vector<std::string> cells = Split(line);
    if (!header_seen) {
      if (cells != header)
        ThrowUserError(path, place, "expected the header " + HeaderText());
      header_seen = true;
      continue;
    }
    if (cells.size() != header.size())
      ThrowUserError(path, place,
                     "expected " + std::to_string(header.size()) + " values, got " + std::to_string(cells.size()));
    TaughtRow r;
    r.line = line_no;
    r.clip = cells[0];
    if (r.clip.empty()) ThrowUserError(path, place + ", column 1 ('clip')", "empty clip path");
    r.clip_path = fs::path(r.clip).is_absolute() ? r.clip : (folder / r.clip).lexically_normal().string();
    {
      const std::string& f = cells[1];
      long v = -1;
      const auto res = std::from_chars(f.data(), f.data() + f.size(), v);
      if (f.empty() || res.ec != std::errc() || res.ptr != f.data() + f.size() || v < 0 || v > 100000000)
        ThrowUserError(path, place + ", column 2 ('frame')", "expected a frame index >= 0, got '" + f + "'");
      r.frame = int(v);
    }
    r.q.resize(kNaoArmJointCount);
    for (int j = 0; j < kNaoArmJointCount; ++j) {
      const std::string& c = cells[size_t(2 + j)];
      char* endp = nullptr;
      const double v = c.empty() ? NAN : std::strtod(c.c_str(), &endp);
      if (c.empty() || endp != c.c_str() + c.size() || !std::isfinite(v) || std::abs(v) > 100.0)
        ThrowUserError(path,
                       place + ", column " + std::to_string(3 + j) + " ('" + kNaoArmJointNames[size_t(j)] + "')",
                       "expected a joint angle in rad, got '" + c + "'");
      r.q[j] = v;
    }
    rows.push_back(std::move(r));
  }
  if (!header_seen) ThrowUserError(path, "", "empty file: expected the header " + HeaderText());
  return rows;
}

SkeletonFrameSet LoadTaughtFrames(const std::string& csv_path, const std::vector<TaughtRow>& rows) {
  SkeletonFrameSet set;
  std::map<std::string, int> clip_index;
  std::vector<std::unique_ptr<SkeletonClip>> clips;
  for (const TaughtRow& r : rows) {
    const std::string place = "line " + std::to_string(r.line);
    auto it = clip_index.find(r.clip_path);
    if (it == clip_index.end()) {
      if (!IsFile(r.clip_path))
        ThrowUserError(csv_path, place, "clip not found: " + r.clip_path + " (clip paths are relative to the CSV)");
      try {
        clips.push_back(std::make_unique<SkeletonClip>(LoadSkeletonClip(r.clip_path)));
      } catch (const UserError& e) {
        throw UserError(std::string(e.what()) + " (named by " + csv_path + ": " + place + ")");
      }
      it = clip_index.emplace(r.clip_path, int(set.clips.size())).first;
      set.clips.push_back(r.clip_path);
    }
    const SkeletonClip& clip = *clips[size_t(it->second)];
    if (r.frame >= clip.info.frames)
      ThrowUserError(csv_path, place,
                     "frame " + std::to_string(r.frame) + " is past the end of " + r.clip + " (" +
                         std::to_string(clip.info.frames) + " frames, 0-based)");
    const SkeletonFrame* kept = nullptr;
    for (const SkeletonFrame& f : clip.frames)
      if (f.frame == r.frame) kept = &f;
    if (!kept) {
      std::string why = "not a kept frame";
      for (const auto& [f, reason] : clip.dropped)
        if (f == r.frame) why = std::string("dropped by the filter (") + DropReasonName(reason) + ")";
      ThrowUserError(csv_path, place, "frame " + std::to_string(r.frame) + " of " + r.clip + " is " + why);
    }
    SkeletonJoints calibrated;
    const CalibrationStatus status = CalibrateSkeleton(kept->joints, calibrated);
    if (status != CalibrationStatus::kOk)
      ThrowUserError(csv_path, place,
                     "frame " + std::to_string(r.frame) + " of " + r.clip + " cannot be calibrated (" +
                         CalibrationStatusName(status) + ")");
    // the class is unknown for a file; kept as waving (the evaluation of taught
    // frames does not split them by class)
    set.add(calibrated, &r.q, SkeletonMotion::kWaving, it->second, r.frame);
  }
  set.features.conservativeResize(set.rows(), kSkeletonFeatureCount);
  set.teacher.conservativeResize(set.rows(), kNaoArmJointCount);
  return set;
}

void WriteTaughtCsv(const std::string& path, const std::vector<TaughtRow>& rows) {
  std::string out = "# teachbench taught frames, version " + std::to_string(kTaughtCsvVersion) + "\n";
  out += HeaderText() + "\n";
  char buf[64];
  for (const TaughtRow& r : rows) {
    out += r.clip + "," + std::to_string(r.frame);
    for (int j = 0; j < kNaoArmJointCount; ++j) {
      std::snprintf(buf, sizeof buf, ",%.17g", r.q[j]);
      out += buf;
    }
    out += "\n";
  }
  WriteFileAtomic(path, out);
}

}  // namespace tb
