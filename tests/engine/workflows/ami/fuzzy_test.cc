#include "engine/workflows/ami/fuzzy.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/common/line_of.h"

namespace tb {
namespace {

// Two rules, computed by hand:
//   e = 4.5: S = tri(0, 2, 6) -> (6 - 4.5) / 4 = 0.375, L = tri(4, 8, 10) -> 0.5 / 4 = 0.125
//   d = 5:   P = trap(0, 0, 3, 7) -> (7 - 5) / 4 = 0.5
//   rule 1: if e is S and d is P then y is Y1 -> min(0.375, 0.5) = 0.375
//   rule 2: if e is L then y is Y2            -> 0.125
//   Y1 = tri(0, 2, 4), Y2 = tri(6, 8, 10) do not overlap; a base-4 triangle
//   clipped at h has area 4 h (2 - h) / 2 and, symmetric, its apex as centroid:
//   areas 1.21875 and 0.46875, centroid (2 * 1.21875 + 8 * 0.46875) / 1.6875 = 11/3.
const char* kTwoRules = R"({
 "format": "teachbench-fuzzy-rules", "version": 1,
 "inputs": [
  {"name": "e", "range": [0, 10], "sets": [
    {"name": "S", "shape": "triangle", "points": [0, 2, 6]},
    {"name": "L", "shape": "triangle", "points": [4, 8, 10]}]},
  {"name": "d", "range": [0, 10], "sets": [{"name": "P", "shape": "trapezoid", "points": [0, 0, 3, 7]}]}
 ],
 "outputs": [{"name": "y", "range": [0, 10], "default": -1, "resolution": 20000, "sets": [
    {"name": "Y1", "shape": "triangle", "points": [0, 2, 4]},
    {"name": "Y2", "shape": "triangle", "points": [6, 8, 10]}]}],
 "rules": ["if e is S and d is P then y is Y1", "if e is L then y is Y2"]
})";

TEST(FuzzyEngine, HandComputedTwoRuleMamdani) {
  const FuzzyEngine e = FuzzyEngine::FromJson(kTwoRules, "two.json");
  const std::vector<double> y = e.infer({4.5, 5.0});
  ASSERT_EQ(e.firing().size(), 2u);
  EXPECT_DOUBLE_EQ(e.firing()[0], 0.375);
  EXPECT_DOUBLE_EQ(e.firing()[1], 0.125);
  EXPECT_NEAR(y[0], 11.0 / 3.0, 1e-6);
  // d = 9: P is 0, only rule 2 fires: the centroid of Y2 clipped, 8.
  EXPECT_NEAR(e.infer({4.5, 9.0})[0], 8.0, 1e-9);
  // e = 1, d = 9: nothing fires, the default.
  EXPECT_EQ(e.infer({1.0, 9.0})[0], -1.0);
}

TEST(FuzzyEngine, Memberships) {
  FuzzySet t{"t", false, {1, 2, 4, 0}};
  EXPECT_DOUBLE_EQ(t.membership(1.5), 0.5);
  EXPECT_DOUBLE_EQ(t.membership(2), 1.0);
  EXPECT_DOUBLE_EQ(t.membership(3.5), 0.25);
  EXPECT_DOUBLE_EQ(t.membership(4.5), 0.0);
  FuzzySet shoulder{"s", true, {0, 0, 1, 2}};
  EXPECT_DOUBLE_EQ(shoulder.membership(0), 1.0);
  EXPECT_DOUBLE_EQ(shoulder.membership(1.5), 0.5);
}

TEST(FuzzyEngine, BundledRulesReproduceSeedOnesExample) {
  const FuzzyEngine e = FuzzyEngine::Load(std::string(TB_ASSETS_DIR) + "/ami/fuzzy_rules.json");
  const int c = e.input("cost"), r = e.input("range"), a = e.output("amplitude"), f = e.output("frequency");
  ASSERT_GE(c, 0);
  ASSERT_GE(r, 0);
  std::vector<double> in(2);
  in[c] = 25.8;  // against the normal class average 32.46 (Table II)
  in[r] = 1.0;   // the subject followed the range precisely
  std::vector<double> out = e.infer(in);
  EXPECT_NEAR(out[a], 1.15, 0.02);  // "adjusting the amplitude ... by a factor of 1.15"
  EXPECT_NEAR(out[f], 0.8, 0.02);   // "and decreasing the frequency by a factor of 0.8"
  // The normal average changes nothing; a high cost goes the other way.
  in[c] = 32.46;
  out = e.infer(in);
  EXPECT_NEAR(out[a], 1.0, 0.02);
  EXPECT_NEAR(out[f], 1.0, 0.02);
  for (double high : {40.0, 45.0, 70.07}) {
    in[c] = high;
    out = e.infer(in);
    EXPECT_LT(out[a], 0.98) << high;
    EXPECT_GT(out[f], 1.02) << high;
  }
  // Lower costs, harder motions: amplitude does not fall, frequency does not rise.
  double prev_a = 0, prev_f = 10;
  for (double cost = 40.0; cost >= 10.0; cost -= 1.0) {
    in[c] = cost;
    out = e.infer(in);
    EXPECT_GE(out[a], prev_a - 1e-9) << cost;
    EXPECT_LE(out[f], prev_f + 1e-9) << cost;
    prev_a = out[a];
    prev_f = out[f];
  }
}

TEST(FuzzyEngine, JsonRoundTrip) {
  const FuzzyEngine e = FuzzyEngine::FromJson(kTwoRules, "two.json");
  const FuzzyEngine back = FuzzyEngine::FromJson(e.toJson(), "back.json");
  EXPECT_EQ(back.rules().size(), 2u);
  EXPECT_NEAR(back.infer({4.5, 5.0})[0], 11.0 / 3.0, 1e-6);
}

std::string Error(const std::string& rules, const std::string& sets_override = "") {
  std::string text = kTwoRules;
  const std::string key = R"("rules": [)";
  const size_t at = text.find(key);
  text = text.substr(0, at) + R"("rules": [)" + rules + "]\n}";
  if (!sets_override.empty()) text = sets_override;
  try {
    FuzzyEngine::FromJson(text, "r.json");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FuzzyEngine, RuleErrorsNameTheRule) {
  // the rules are written on the line of "rules": [ (lines counted in the text)
  const std::string r = "r.json: " + LineOf(kTwoRules, R"("rules": [)") + ": ";
  const std::string points = "r.json: " + LineOf(kTwoRules, "[0, 2, 6]") + ": ";
  EXPECT_EQ(Error(R"("if e is Q then y is Y1")"), r + "rules[0]: unknown set 'Q' of input 'e' (sets: S, L)");
  EXPECT_EQ(Error(R"("if e is S then y is Y1", "if x is S then y is Y1")"),
            r + "rules[1]: unknown input 'x' (inputs: e, d)");
  EXPECT_EQ(Error(R"("if e is S then z is Y1")"), r + "rules[0]: unknown output 'z' (outputs: y)");
  EXPECT_EQ(Error(R"("when e is S then y is Y1")"), r + "rules[0]: expected 'if' at word 1 of 'when e is S then y is Y1'");
  EXPECT_EQ(Error(R"("if e is S then y is Y1 or")"), r + "rules[0]: unexpected 'or' at word 9 of 'if e is S then y is Y1 or'");
  EXPECT_EQ(Error(R"("if e is S then y")"), r + "rules[0]: incomplete term at word 6 of 'if e is S then y'");
  EXPECT_EQ(Error(R"("if e is S then y is Y1 with 2")"), r + "rules[0]: 'with' needs a weight in [0, 1]");
  EXPECT_EQ(Error(R"(3)"), r + "rules[0]: expected a rule as text: \"if X is A and .. then Y is B\"");
  std::string bad = kTwoRules;
  bad.replace(bad.find("[0, 2, 6]"), 9, "[0, 6, 2]");
  EXPECT_EQ(Error("", bad), points + "inputs[0].sets[0].points: must not decrease");
  bad = kTwoRules;
  bad.replace(bad.find("[0, 2, 6]"), 9, "[0, 2]");
  EXPECT_EQ(Error("", bad), points + "inputs[0].sets[0].points: expected 3 numbers, got 2");
}

// A misspelt key of a set (a "shap" left the shape unread) or of a variable.
TEST(FuzzyEngine, UnknownKeysAreRefused) {
  std::string text = kTwoRules;
  text.replace(text.find("\"range\": [0, 10], \"sets\""), 8, "\"scal\": 2, \"range\":");
  EXPECT_EQ(Error("", text), "r.json: " + LineOf(text, "\"scal\"") +
                                 ": inputs[0].scal: unknown key; did you mean 'scale'? known keys here: name, range, "
                                 "scale, sets");
  text = kTwoRules;
  text.replace(text.find("\"shape\": \"trapezoid\""), 7, "\"shap\": 1, \"shape\"");
  EXPECT_EQ(Error("", text), "r.json: " + LineOf(text, "\"shap\"") +
                                 ": inputs[1].sets[0].shap: unknown key; did you mean 'shape'? known keys here: name, "
                                 "shape, points");
}

}  // namespace
}  // namespace tb
