// Small text helpers shared by our mesh readers (STL, OBJ, Collada).
#pragma once

#include <algorithm>
#include <string>
#include <string_view>

namespace tb::mesh_text {

inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// The first `max` bytes of `text` with every byte outside printable ASCII as
// '?', so a message quoting a file stays one readable line.
inline std::string Printable(std::string_view text, size_t max = 24) {
  std::string out(text.substr(0, max));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}

// "line N" (1-based) of byte `pos` of `text`.
inline std::string LineOf(std::string_view text, size_t pos) {
  return "line " + std::to_string(1 + std::count(text.begin(), text.begin() + long(std::min(pos, text.size())), '\n'));
}

}  // namespace tb::mesh_text
