#include "engine/core/error.h"

#include <algorithm>
#include <cctype>

namespace tb {

void ThrowUserError(const std::string& file, const std::string& place, const std::string& what) {
  std::string msg = file;
  if (!place.empty()) msg += ": " + place;
  msg += ": " + what;
  // one line whatever the file held: a value quoted from it (a path, a key)
  // may carry line breaks, tabs or escape sequences
  for (char& c : msg)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  throw UserError(msg);
}

namespace {

// Optimal string alignment distance in half edits: a change of case alone
// costs 1, any other insertion, deletion, substitution or swap 2.
int HalfEdits(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = int(2 * i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = int(2 * j);
  auto sub = [](char x, char y) {
    if (x == y) return 0;
    return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y)) ? 1 : 2;
  };
  for (size_t i = 1; i <= n; ++i)
    for (size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 2, d[i][j - 1] + 2, d[i - 1][j - 1] + sub(a[i - 1], b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 2);
    }
  return d[n][m];
}

}  // namespace

std::string NearestName(const std::string& word, const std::vector<std::string>& known) {
  if (word.empty() || word.size() > 200) return "";
  const size_t len = word.size();
  const int limit = len <= 2 ? 1 : 2 * (len <= 4 ? 1 : len <= 8 ? 2 : 3);
  std::string best;
  int best_d = limit + 1;
  for (const std::string& k : known) {
    if (k == word || k.empty() || k.size() > 200) continue;
    const int d = HalfEdits(word, k);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& known) {
  const std::string n = NearestName(word, known);
  return n.empty() ? std::string() : "did you mean '" + n + "'?";
}

}  // namespace tb
