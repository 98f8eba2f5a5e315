// "line N" of the first occurrence of `needle` in `text` (counted here, so
// tests check the reader's line numbers against an independent count).
#pragma once

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

namespace tb {

inline std::string LineOf(const std::string& text, const std::string& needle, size_t from = 0) {
  const size_t at = text.find(needle, from);
  EXPECT_NE(at, std::string::npos) << "no '" << needle << "' in the text";
  if (at == std::string::npos) return "line ?";
  return "line " + std::to_string(1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
}

}  // namespace tb
