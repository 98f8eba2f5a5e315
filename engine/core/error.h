// Errors a user can fix (a bad file, a bad option) versus programmer bugs.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace tb {

// Thrown for bad user input: the message names the file, the place in it and
// what to change, on one line ("scene.json: objects[2].size: expected 3
// numbers, got 2"). The CLI turns it into exit code 2; the GUI shows it.
class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& message) : std::runtime_error(message) {}
};

// Builds "FILE: PLACE: WHAT" and throws UserError. PLACE may be empty. Control
// characters (a line break in a quoted value, say) become '?', so the message
// is one line.
[[noreturn]] void ThrowUserError(const std::string& file, const std::string& place,
                                 const std::string& what);

// The name in `known` nearest to `word` by edit distance (insertions,
// deletions, substitutions and swaps of neighbours; case counts half), or ""
// when none is close: a change of case for words of 1-2 characters, at most 1
// edit up to 4 characters, 2 up to 8, 3 beyond (a misspelling, not another
// name).
std::string NearestName(const std::string& word, const std::vector<std::string>& known);
// "did you mean 'distance'?" for NearestName(word, known), or "".
std::string DidYouMean(const std::string& word, const std::vector<std::string>& known);

}  // namespace tb
