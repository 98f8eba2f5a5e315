#include "engine/skeleton/ntu_skeleton.h"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

constexpr int kInfoValues = 10;
constexpr int kJointValues = 12;
constexpr int kMaxTokens = 16;  // more than any line needs; extra tokens are only counted

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// Splits a line into whitespace-separated tokens without allocating; counts
// every token but keeps only the first kMaxTokens.
struct Tokens {
  std::array<std::string_view, kMaxTokens> items;
  int count = 0;
};

void tokenize(std::string_view line, Tokens& out) {
  out.count = 0;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSpace(line[i])) ++i;
    if (i >= line.size()) break;
    size_t b = i;
    while (i < line.size() && !isSpace(line[i])) ++i;
    if (out.count < kMaxTokens) out.items[size_t(out.count)] = line.substr(b, i - b);
    ++out.count;
  }
}

// The token quoted for a message: shortened, unprintable bytes as '?', so
// the message stays one readable line.
std::string shown(std::string_view token) {
  constexpr size_t kMax = 30;
  std::string s(token.substr(0, kMax));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  if (token.size() > kMax) s += "...";
  return "'" + s + "'";
}

// Reads the file line by line, skipping blank lines, and knows the line
// number of the last line it returned, for messages.
class LineReader {
 public:
  LineReader(std::string_view text, const std::string& source) : text_(text), source_(source) {
    if (text_.size() >= 3 && static_cast<unsigned char>(text_[0]) == 0xEF &&
        static_cast<unsigned char>(text_[1]) == 0xBB && static_cast<unsigned char>(text_[2]) == 0xBF)
      text_.remove_prefix(3);
  }

  // Next non-blank line tokenized into `tokens`; false at the end of the text.
  bool next(Tokens& tokens) {
    while (pos_ < text_.size()) {
      size_t nl = text_.find('\n', pos_);
      size_t end = nl == std::string_view::npos ? text_.size() : nl;
      std::string_view line = text_.substr(pos_, end - pos_);
      pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
      ++line_;
      tokenize(line, tokens);
      if (tokens.count > 0) return true;
    }
    return false;
  }

  // "line N" of the last line returned (after the end: one past the last line).
  std::string place() const { return "line " + std::to_string(line_); }
  int lineNumber() const { return line_; }
  std::string endPlace() const { return "line " + std::to_string(line_ + (atEndOfLine() ? 1 : 0)); }
  [[noreturn]] void fail(const std::string& what) const { ThrowUserError(source_, place(), what); }
  [[noreturn]] void failAtEnd(const std::string& what) const { ThrowUserError(source_, endPlace(), what); }

  void expectCount(const Tokens& t, int n, const char* what) const {
    if (t.count == n) return;
    std::string msg = "expected " + std::to_string(n) + (n == 1 ? " value" : " values");
    if (what[0] != '\0') msg += std::string(" (") + what + ")";
    msg += ", got " + std::to_string(t.count);
    fail(msg);
  }

  double number(const Tokens& t, int i) const {
    std::string_view s = t.items[size_t(i)];
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars rejects a leading '+'
    double v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec == std::errc::result_out_of_range)
      fail("value " + std::to_string(i + 1) + " is out of range " + shown(t.items[size_t(i)]));
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      fail("value " + std::to_string(i + 1) + " is not a number " + shown(t.items[size_t(i)]));
    if (!std::isfinite(v)) fail("value " + std::to_string(i + 1) + " is not finite " + shown(t.items[size_t(i)]));
    return v;
  }

  // A number that must be a whole value in [lo, hi] (counts, states, flags).
  long long integer(const Tokens& t, int i, long long lo, long long hi, const char* what) const {
    double v = number(t, i);
    if (std::floor(v) != v || v < double(lo) || v > double(hi))
      fail(std::string(what) + " must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
           ", got " + shown(t.items[size_t(i)]));
    return static_cast<long long>(v);
  }

  uint64_t bodyId(const Tokens& t, int i) const {
    std::string_view s = t.items[size_t(i)];
    uint64_t v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      fail("value " + std::to_string(i + 1) + " (bodyID) is not a whole number " + shown(s));
    return v;
  }

 private:
  bool atEndOfLine() const { return pos_ >= text_.size() && !text_.empty() && text_.back() == '\n'; }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
  int line_ = 0;
};

std::string frameOf(int f, int frames) {
  return "frame " + std::to_string(f + 1) + " of " + std::to_string(frames);
}

void appendf(std::string& out, const char* fmt, double v) {
  char buf[40];
  int n = std::snprintf(buf, sizeof buf, fmt, v);
  out.append(buf, size_t(std::max(0, n)));
}

void appendNumber(std::string& out, double v) {
  if (v == 0.0) v = 0.0;  // no "-0"
  appendf(out, "%.7g", v);
}

void appendInt(std::string& out, long long v) { out += std::to_string(v); }

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + long(n / 2), v.end());
  double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  double lo = *std::max_element(v.begin(), v.begin() + long(n / 2));
  return 0.5 * (lo + hi);
}

// Arm bones: (from, to) NTU joints, in SkeletonClipInfo::median_arm_bone_m order.
constexpr std::array<std::array<int, 2>, 4> kArmBones = {{{kNtuLeftShoulder, kNtuLeftElbow},
                                                          {kNtuLeftElbow, kNtuLeftWrist},
                                                          {kNtuRightShoulder, kNtuRightElbow},
                                                          {kNtuRightElbow, kNtuRightWrist}}};
constexpr std::array<int, 6> kArmJoints = {kNtuLeftShoulder,  kNtuLeftElbow,  kNtuLeftWrist,
                                           kNtuRightShoulder, kNtuRightElbow, kNtuRightWrist};

double boneLength(const NtuBody& b, int bone) {
  return (b.joints[size_t(NtuIndex(kArmBones[size_t(bone)][1]))].position -
          b.joints[size_t(NtuIndex(kArmBones[size_t(bone)][0]))].position)
      .norm();
}

}  // namespace

NtuClip ParseNtuSkeleton(std::string_view text, const std::string& source) {
  LineReader in(text, source);
  Tokens t;
  if (!in.next(t)) ThrowUserError(source, "", "empty file: expected the frame count on the first line");
  in.expectCount(t, 1, "the frame count");
  const long long frames = in.integer(t, 0, 0, std::numeric_limits<int>::max(), "the frame count");

  NtuClip clip;
  // a frame takes at least one line, so never reserve more than the text can hold
  clip.frames.reserve(size_t(std::min<long long>(frames, (long long)(text.size() / 2 + 1))));
  for (int f = 0; f < frames; ++f) {
    if (!in.next(t))
      in.failAtEnd("file ends before " + frameOf(f, int(frames)) +
                   " (line 1 says " + std::to_string(frames) + " frames; truncated file?)");
    in.expectCount(t, 1, "the body count");
    const int count_line = in.lineNumber();
    const int bodies = int(in.integer(t, 0, 0, std::numeric_limits<int>::max(), "the body count"));
    NtuFrame& frame = clip.frames.emplace_back();
    for (int b = 0; b < bodies; ++b) {
      if (!in.next(t))
        ThrowUserError(source, "line " + std::to_string(count_line),
                       "body count " + std::to_string(bodies) + " runs past the end of the file (only " +
                           std::to_string(b) + (b == 1 ? " body follows" : " bodies follow") + ", in " +
                           frameOf(f, int(frames)) + ")");
      if (t.count == 1 && b > 0)
        in.fail("expected a body info line of 10 values, got 1 (does the body count " + std::to_string(bodies) +
                " on line " + std::to_string(count_line) + " say too many?)");
      in.expectCount(t, kInfoValues, "the body info line");
      NtuBody& body = frame.bodies.emplace_back();
      body.body_id = in.bodyId(t, 0);
      body.clipped_edges = int(in.integer(t, 1, 0, std::numeric_limits<int>::max(), "clipedEdges"));
      body.hand_left_confidence = int(in.integer(t, 2, 0, 255, "handLeftConfidence"));
      body.hand_left_state = int(in.integer(t, 3, 0, 255, "handLeftState"));
      body.hand_right_confidence = int(in.integer(t, 4, 0, 255, "handRightConfidence"));
      body.hand_right_state = int(in.integer(t, 5, 0, 255, "handRightState"));
      body.is_restricted = int(in.integer(t, 6, 0, 255, "isRestricted"));
      body.lean = {in.number(t, 7), in.number(t, 8)};
      body.tracking_state = int(in.integer(t, 9, 0, 255, "trackingState"));

      if (!in.next(t))
        in.failAtEnd("file ends before the joint count of body " + std::to_string(b + 1) + " in " +
                     frameOf(f, int(frames)) + " (truncated file?)");
      in.expectCount(t, 1, "the joint count");
      const long long joints = in.integer(t, 0, 0, std::numeric_limits<int>::max(), "the joint count");
      if (joints != kNtuJointCount)
        in.fail("expected 25 joints (Kinect v2), got " + std::to_string(joints));
      for (int j = 0; j < kNtuJointCount; ++j) {
        if (!in.next(t))
          in.failAtEnd("file ends before joint " + std::to_string(j + 1) + " of body " + std::to_string(b + 1) +
                       " in " + frameOf(f, int(frames)) + " (truncated file?)");
        in.expectCount(t, kJointValues, "");
        NtuJoint& joint = body.joints[size_t(j)];
        joint.position = {in.number(t, 0), in.number(t, 1), in.number(t, 2)};
        joint.depth_xy = {in.number(t, 3), in.number(t, 4)};
        joint.color_xy = {in.number(t, 5), in.number(t, 6)};
        joint.orientation = {in.number(t, 7), in.number(t, 8), in.number(t, 9), in.number(t, 10)};
        joint.tracking_state = int(in.integer(t, 11, 0, 2, "the tracking state"));
      }
    }
  }
  if (in.next(t))
    in.fail("unexpected content after the last frame (line 1 says " + std::to_string(frames) + " frames)");
  return clip;
}

NtuClip ReadNtuSkeleton(const std::string& path) { return ParseNtuSkeleton(ReadFile(path), path); }

std::string FormatNtuSkeleton(const NtuClip& clip) {
  std::string out;
  size_t bodies = 0;
  for (const NtuFrame& f : clip.frames) bodies += f.bodies.size();
  out.reserve(16 + clip.frames.size() * 4 + bodies * (64 + kNtuJointCount * 120));
  appendInt(out, long(clip.frames.size()));
  out += '\n';
  for (const NtuFrame& f : clip.frames) {
    appendInt(out, long(f.bodies.size()));
    out += '\n';
    for (const NtuBody& b : f.bodies) {
      char id[32];
      std::snprintf(id, sizeof id, "%" PRIu64, b.body_id);
      out += id;
      for (int v : {b.clipped_edges, b.hand_left_confidence, b.hand_left_state, b.hand_right_confidence,
                    b.hand_right_state, b.is_restricted}) {
        out += ' ';
        appendInt(out, v);
      }
      out += ' ';
      appendNumber(out, b.lean.x());
      out += ' ';
      appendNumber(out, b.lean.y());
      out += ' ';
      appendInt(out, b.tracking_state);
      out += "\n25\n";
      for (const NtuJoint& j : b.joints) {
        const double values[11] = {j.position.x(),    j.position.y(),    j.position.z(),    j.depth_xy.x(),
                                   j.depth_xy.y(),    j.color_xy.x(),    j.color_xy.y(),    j.orientation[0],
                                   j.orientation[1], j.orientation[2], j.orientation[3]};
        for (double v : values) {
          appendNumber(out, v);
          out += ' ';
        }
        appendInt(out, j.tracking_state);
        out += '\n';
      }
    }
  }
  return out;
}

void WriteNtuSkeleton(const std::string& path, const NtuClip& clip) {
  WriteFileAtomic(path, FormatNtuSkeleton(clip));
}

const char* DropReasonName(DropReason reason) {
  switch (reason) {
    case DropReason::kNoMainBody: return "no_main_body";
    case DropReason::kUntrackedArmJoint: return "untracked_arm_joint";
    case DropReason::kBoneLengthJump: return "bone_length_jump";
  }
  return "?";
}

SkeletonClip ExtractMainBody(const NtuClip& clip, const SkeletonFilterOptions& options) {
  SkeletonClip out;
  SkeletonClipInfo& info = out.info;
  info.frames = int(clip.frames.size());

  // bodies seen, counted once per frame
  std::unordered_map<uint64_t, size_t> index;
  for (const NtuFrame& f : clip.frames) {
    for (size_t b = 0; b < f.bodies.size(); ++b) {
      const NtuBody& body = f.bodies[b];
      bool repeated = false;  // the same id twice in one frame counts once
      for (size_t k = 0; k < b; ++k) repeated = repeated || f.bodies[k].body_id == body.body_id;
      if (repeated) continue;
      auto [it, inserted] = index.emplace(body.body_id, info.bodies.size());
      if (inserted) info.bodies.push_back({body.body_id, 0, 0});
      SeenBody& seen = info.bodies[it->second];
      ++seen.frames;
      for (const NtuJoint& j : body.joints) seen.tracked_joints += j.tracking_state == kNtuTracked ? 1 : 0;
    }
  }
  const SeenBody* main = nullptr;
  for (const SeenBody& b : info.bodies)
    if (!main || b.frames > main->frames || (b.frames == main->frames && b.tracked_joints > main->tracked_joints))
      main = &b;
  if (main) {
    info.has_main_body = true;
    info.main_body_id = main->body_id;
  }

  // candidates: frames with the main body and its arm joints tracked
  std::vector<const NtuBody*> body_of(clip.frames.size(), nullptr);
  std::array<std::vector<double>, 4> lengths;
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    const NtuBody* body = nullptr;
    if (main)
      for (const NtuBody& b : clip.frames[f].bodies)
        if (b.body_id == main->body_id) {
          body = &b;
          break;
        }
    if (!body) {
      out.dropped.emplace_back(int(f), DropReason::kNoMainBody);
      continue;
    }
    bool tracked = true;
    for (int j : kArmJoints) tracked = tracked && body->joints[size_t(NtuIndex(j))].tracking_state != kNtuNotTracked;
    if (!tracked) {
      out.dropped.emplace_back(int(f), DropReason::kUntrackedArmJoint);
      continue;
    }
    body_of[f] = body;
    for (int k = 0; k < 4; ++k) lengths[size_t(k)].push_back(boneLength(*body, k));
  }
  for (int k = 0; k < 4; ++k) info.median_arm_bone_m[size_t(k)] = median(lengths[size_t(k)]);

  for (size_t f = 0; f < clip.frames.size(); ++f) {
    const NtuBody* body = body_of[f];
    if (!body) continue;
    bool jump = false;
    for (int k = 0; k < 4; ++k) {
      const double m = info.median_arm_bone_m[size_t(k)];
      jump = jump || std::abs(boneLength(*body, k) - m) > options.bone_jump_fraction * m;
    }
    if (jump) {
      out.dropped.emplace_back(int(f), DropReason::kBoneLengthJump);
      continue;
    }
    SkeletonFrame& kept = out.frames.emplace_back();
    kept.frame = int(f);
    for (int j = 0; j < kNtuJointCount; ++j) kept.joints[size_t(j)] = body->joints[size_t(j)].position;
  }
  std::sort(out.dropped.begin(), out.dropped.end());
  for (const auto& [f, reason] : out.dropped) {
    (void)f;
    switch (reason) {
      case DropReason::kNoMainBody: ++info.dropped_no_main_body; break;
      case DropReason::kUntrackedArmJoint: ++info.dropped_untracked_arm_joint; break;
      case DropReason::kBoneLengthJump: ++info.dropped_bone_length_jump; break;
    }
  }
  info.valid_frames = int(out.frames.size());
  return out;
}

SkeletonClip LoadSkeletonClip(const std::string& path, const SkeletonFilterOptions& options) {
  return ExtractMainBody(ReadNtuSkeleton(path), options);
}

}  // namespace tb
