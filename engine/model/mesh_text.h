// Small text helpers shared by our mesh readers (STL, OBJ, Collada).
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "engine/core/error.h"

namespace tb::mesh_text {

// What one mesh file may hold (or expand to, through Collada's instances):
// enough for any robot link, small enough that a hostile file cannot take the memory.
inline constexpr size_t kMaxTriangles = 5'000'000;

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

// A text mesh format (`kind`: "an OBJ file") cannot hold a NUL byte.
inline void RefuseNul(const std::string& path, std::string_view text, const char* kind) {
  if (const size_t nul = text.find('\0'); nul != std::string_view::npos)
    ThrowUserError(path, LineOf(text, nul),
                   std::string("has a NUL byte, which ") + kind + " cannot hold; fix or re-export the mesh");
}

// [+-] digits [. digits] [e [+-] digits], at least one digit before the
// exponent, and finite as a double: the value, or NaN when it is not one.
inline double Decimal(std::string_view w) {
  size_t i = 0, digits = 0;
  if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
  for (; i < w.size() && std::isdigit(static_cast<unsigned char>(w[i])); ++i) ++digits;
  if (i < w.size() && w[i] == '.')
    for (++i; i < w.size() && std::isdigit(static_cast<unsigned char>(w[i])); ++i) ++digits;
  if (digits == 0) return std::nan("");
  if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
    ++i;
    if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
    const size_t exponent = i;
    while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i;
    if (i == exponent) return std::nan("");
  }
  if (i != w.size()) return std::nan("");
  const std::string_view number = w[0] == '+' ? w.substr(1) : w;  // from_chars takes no '+'
  double v = std::nan("");
  const auto [ptr, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  return ec == std::errc() && ptr == number.data() + number.size() && std::isfinite(v) ? v : std::nan("");
}

}  // namespace tb::mesh_text
