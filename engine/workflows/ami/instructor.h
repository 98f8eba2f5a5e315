// Instructor mode (Taghavi et al., n.d., §III-B): the robot starts at the person's own
// factors (an easier motion they can do) and steps the difficulty towards the
// default motion, and beyond it, as the person's DTW cost falls.
//
// The rule, editable as a JSON file (teachbench-ami-instructor):
//   level L in [0, max_level]: L = 0 plays the person's factors, L = 1 the
//   default's, L > 1 goes further along the same line,
//     alpha(L) = alpha_p + L (alpha_d - alpha_p),  w(L) = w_p + L (w_d - w_p),
//   clamped to the safe range.
//   After each assessed cycle the person's DTW cost against the motion the
//   robot plays (one cycle, abs cost) is normalised by the cycle's samples and
//   the default motion's range: c = cost / (samples * range), a mean error as
//   a fraction of the range.
//   c <= raise_below for `patience` assessments in a row: L += step;
//   c >= lower_above: L -= step (back to an easier motion at once);
//   otherwise hold.
#pragma once

#include <string>

#include "engine/workflows/ami/estimator.h"

namespace tb {

constexpr int kInstructorRuleVersion = 1;

struct InstructorRule {
  double step = 0.25;         // level change per decision
  double max_level = 1.25;    // 1 = the default motion; above: harder than the default
  double raise_below = 0.05;  // normalised cost at or under which the person is doing well
  double lower_above = 0.15;  // normalised cost at or over which the motion is too hard
  int patience = 2;           // good assessments in a row before a raise

  // Throws UserError "SOURCE: KEY: what" for values that make no sense.
  void validate(const std::string& source) const;
};

std::string InstructorRuleToJson(const InstructorRule& rule);
InstructorRule InstructorRuleFromJson(const std::string& text, const std::string& source);
InstructorRule LoadInstructorRule(const std::string& path);

struct Factors {
  double alpha = 1.0, w = 0.11;
};

enum class InstructorDecision { kHold, kRaise, kLower };
const char* InstructorDecisionName(InstructorDecision d);

// Normalised cost of the rule: cost / (samples * range).
double NormalisedCycleCost(double dtw_cost, int samples, double range);

class InstructorMode {
 public:
  InstructorMode(const InstructorRule& rule, Factors person, Factors default_factors, SafeRange range);
  double level() const { return level_; }
  Factors factors() const { return factorsAt(level_); }
  Factors factorsAt(double level) const;
  // One assessment with normalised cost c; returns what the rule did.
  InstructorDecision assess(double c);

 private:
  InstructorRule rule_;
  Factors person_, default_;
  SafeRange range_;
  double level_ = 0.0;
  int good_in_a_row_ = 0;
};

}  // namespace tb
