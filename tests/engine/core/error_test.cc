// ThrowUserError's message is one line, whatever a quoted value holds.
#include "engine/core/error.h"

#include <string>

#include <gtest/gtest.h>

namespace tb {
namespace {

TEST(UserErrorMessage, NamesFilePlaceAndWhatOnOneLine) {
  try {
    ThrowUserError("a.json", "line 3: csv", "file not found: data\r\n\tx\x1b[2J.csv (\xc3\xa9)");
    FAIL() << "no error";
  } catch (const UserError& e) {
    // control characters become '?'; UTF-8 (a file name's accent) is kept
    EXPECT_EQ(std::string(e.what()), "a.json: line 3: csv: file not found: data???x?[2J.csv (\xc3\xa9)");
  }
  try {
    ThrowUserError("b.csv", "", "empty");
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "b.csv: empty");
  }
}

}  // namespace
}  // namespace tb
