#include "engine/workflows/ami/instructor.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

TEST(InstructorMode, LevelsRunFromThePersonThroughTheDefaultAndBeyond) {
  const InstructorMode m(InstructorRule{}, {0.8, 0.07}, {1.0, 0.11}, SafeRange{});
  EXPECT_DOUBLE_EQ(m.factorsAt(0).alpha, 0.8);
  EXPECT_DOUBLE_EQ(m.factorsAt(0).w, 0.07);
  EXPECT_DOUBLE_EQ(m.factorsAt(1).alpha, 1.0);
  EXPECT_DOUBLE_EQ(m.factorsAt(1).w, 0.11);
  EXPECT_NEAR(m.factorsAt(1.25).alpha, 1.05, 1e-12);
  EXPECT_NEAR(m.factorsAt(1.25).w, 0.12, 1e-12);
  SafeRange tight;
  tight.alpha_max = 1.02;
  EXPECT_DOUBLE_EQ(InstructorMode(InstructorRule{}, {0.8, 0.07}, {1.0, 0.11}, tight).factorsAt(1.25).alpha, 1.02);
}

TEST(InstructorMode, RaisesAfterPatienceGoodCyclesLowersAtOnceAndStaysInBounds) {
  InstructorRule rule;  // step 0.25, max 1.25, raise <= 0.05, lower >= 0.15, patience 2
  InstructorMode m(rule, {0.8, 0.07}, {1.0, 0.11}, SafeRange{});
  EXPECT_EQ(m.assess(0.2), InstructorDecision::kHold);  // already at the easiest
  EXPECT_EQ(m.assess(0.04), InstructorDecision::kHold);
  EXPECT_EQ(m.assess(0.04), InstructorDecision::kRaise);
  EXPECT_DOUBLE_EQ(m.level(), 0.25);
  EXPECT_EQ(m.assess(0.04), InstructorDecision::kHold);
  EXPECT_EQ(m.assess(0.10), InstructorDecision::kHold);  // between: resets the count
  EXPECT_EQ(m.assess(0.04), InstructorDecision::kHold);
  EXPECT_EQ(m.assess(0.04), InstructorDecision::kRaise);
  EXPECT_DOUBLE_EQ(m.level(), 0.5);
  EXPECT_EQ(m.assess(0.3), InstructorDecision::kLower);
  EXPECT_DOUBLE_EQ(m.level(), 0.25);
  for (int k = 0; k < 40; ++k) m.assess(0.0);
  EXPECT_DOUBLE_EQ(m.level(), 1.25);
  EXPECT_NEAR(m.factors().alpha, 1.05, 1e-12);
}

TEST(InstructorRuleFile, RoundTripAndErrors) {
  InstructorRule r;
  r.step = 0.5;
  r.patience = 3;
  const InstructorRule back = InstructorRuleFromJson(InstructorRuleToJson(r), "rule.json");
  EXPECT_DOUBLE_EQ(back.step, 0.5);
  EXPECT_EQ(back.patience, 3);
  auto error = [](const std::string& text) -> std::string {
    try {
      InstructorRuleFromJson(text, "rule.json");
    } catch (const UserError& e) {
      return e.what();
    }
    return "(no error)";
  };
  const std::string head = R"({"format": "teachbench-ami-instructor", "version": 1, "step": 0.25, "max_level": 1.25, )";
  EXPECT_EQ(error(head + R"("raise_below": 0.2, "lower_above": 0.1, "patience": 2})"),
            "rule.json: lower_above: must be greater than raise_below");
  EXPECT_EQ(error(head + R"("raise_below": 0.05, "lower_above": 0.1})"), "rule.json: line 1: patience: missing; add \"patience\": <whole number>");
  EXPECT_EQ(error(head + R"("raise_below": "low", "lower_above": 0.1, "patience": 2})"),
            "rule.json: line 1: raise_below: expected a number, got string \"low\"");
}

TEST(InstructorRuleFile, BundledRuleIsTheDefault) {
  const InstructorRule r = LoadInstructorRule(std::string(TB_ASSETS_DIR) + "/ami/instructor_rule.json");
  const InstructorRule d;
  EXPECT_EQ(r.step, d.step);
  EXPECT_EQ(r.max_level, d.max_level);
  EXPECT_EQ(r.raise_below, d.raise_below);
  EXPECT_EQ(r.lower_above, d.lower_above);
  EXPECT_EQ(r.patience, d.patience);
}

TEST(InstructorMode, NormalisedCost) { EXPECT_DOUBLE_EQ(NormalisedCycleCost(5.7, 57, 0.5), 0.2); }

// A misspelt key kept its default silently (the instructor raised at another cost).
TEST(InstructorRuleFile, UnknownKeysAreRefused) {
  InstructorRule r;
  std::string text = InstructorRuleToJson(r);
  text.replace(text.find("\"patience\""), 10, "\"patiense\": 2, \"patience\"");
  try {
    InstructorRuleFromJson(text, "rule.json");
    ADD_FAILURE() << "accepted";
  } catch (const UserError& e) {
    const auto line = 1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(text.find("patiense")), '\n');
    EXPECT_EQ(std::string(e.what()).rfind("rule.json: line " + std::to_string(line) +
                                              ": patiense: unknown key; did you mean 'patience'?",
                                          0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace tb
