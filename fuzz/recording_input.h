// The input of fuzz_recording, shared with tb_fuzz_seeds: a mode byte, then a
// recording folder's files joined by kRecordingFileSeparator — meta.json first,
// then the file of each stream meta.json lists, in its order (a missing part
// leaves that file out).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tb::fuzz {

inline constexpr std::string_view kRecordingFileSeparator = "\n--tb-fuzz-next-file--\n";

// Mode byte: bits 0-1 pick what runs after Recording::Open (0: only the
// alignment the exporters use, in memory; 1: export csv; 2: hdf5; 3: json),
// bit 2 sets --allow-partial.
inline std::string PackRecording(char mode, const std::vector<std::string>& files) {
  std::string out(1, mode);
  for (size_t i = 0; i < files.size(); ++i) {
    if (i > 0) out += kRecordingFileSeparator;
    out += files[i];
  }
  return out;
}

inline std::vector<std::string_view> SplitRecording(std::string_view body) {
  std::vector<std::string_view> parts;
  for (;;) {
    const size_t at = body.find(kRecordingFileSeparator);
    parts.push_back(body.substr(0, at));
    if (at == std::string_view::npos) return parts;
    body.remove_prefix(at + kRecordingFileSeparator.size());
  }
}

}  // namespace tb::fuzz
