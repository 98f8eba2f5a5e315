// A small Mamdani fuzzy inference engine (our own code; fuzzylite is GPL and
// is not linked): triangular and trapezoidal sets, AND = min, implication =
// min (clipping), aggregation = max, centroid defuzzification. Multi-Joint AMI, n.d., uses it
// to turn the SODTW cost (relative to the class average) and the range of
// motion into amplitude and frequency factors for the reference generator.
//
// The rule base is a versioned JSON file (teachbench-fuzzy-rules):
//   {"format": "teachbench-fuzzy-rules", "version": 1,
//    "inputs":  [{"name": "cost", "range": [0, 3], "scale": 32.46,
//                 "sets": [{"name": "low", "shape": "triangle", "points": [0.5, 0.8, 1.0]}, ..]}, ..],
//    "outputs": [{"name": "amplitude", "range": [0.5, 1.5], "default": 1, "resolution": 1000,
//                 "sets": [..]}, ..],
//    "rules": ["if cost is low and range is matched then amplitude is larger and frequency is slower", ..]}
// A crisp input is divided by its "scale" (default 1) and clamped to its
// range before fuzzification, so shoulder sets at the range's ends hold
// beyond them. Triangles have 3 points (a <= b <= c), trapezoids 4
// (a <= b <= c <= d). A rule is "if TERM [and TERM].. then TERM [and TERM]..
// [with WEIGHT]", TERM = "VARIABLE is SET"; OR is two rules (max aggregation).
// An output no rule reaches takes its "default". The centroid is taken over
// "resolution" equal cells of the output range (midpoint rule).
#pragma once

#include <string>
#include <vector>

namespace tb {

constexpr int kFuzzyRulesVersion = 1;

struct FuzzySet {
  std::string name;
  bool trapezoid = false;
  double p[4] = {0, 0, 0, 0};  // a, b, c (, d)
  double membership(double x) const;
};

struct FuzzyVariable {
  std::string name;
  double min = 0.0, max = 1.0;
  double scale = 1.0;          // inputs: crisp value / scale
  double default_value = 0.0;  // outputs: when no rule fires
  int resolution = 1000;       // outputs: centroid cells
  std::vector<FuzzySet> sets;
  int set(const std::string& name) const;  // -1 if absent
};

struct FuzzyTerm {
  int variable = 0, set = 0;
};

struct FuzzyRule {
  std::vector<FuzzyTerm> when;  // inputs, combined with min
  std::vector<FuzzyTerm> then;  // outputs
  double weight = 1.0;
  std::string text;
};

class FuzzyEngine {
 public:
  FuzzyEngine() = default;
  // Throws UserError "SOURCE: KEY: what" ("rules.json: rules[2]: unknown set
  // 'hihg' of input 'cost' (sets: low, normal, high)").
  static FuzzyEngine FromJson(const std::string& text, const std::string& source);
  static FuzzyEngine Load(const std::string& path);
  std::string toJson() const;

  const std::string& description() const { return description_; }
  const std::vector<FuzzyVariable>& inputs() const { return inputs_; }
  const std::vector<FuzzyVariable>& outputs() const { return outputs_; }
  const std::vector<FuzzyRule>& rules() const { return rules_; }
  int input(const std::string& name) const;   // -1 if absent
  int output(const std::string& name) const;

  // Crisp inputs (inputs().size() values, in order) to crisp outputs. No
  // allocation after the first call; not thread-safe (one engine per thread).
  void infer(const double* inputs, double* outputs) const;
  std::vector<double> infer(const std::vector<double>& inputs) const;
  // Each rule's firing strength in the last infer() (for plots and the GUI).
  const std::vector<double>& firing() const { return firing_; }

 private:
  std::string description_;  // free text kept through load and save
  std::vector<FuzzyVariable> inputs_, outputs_;
  std::vector<FuzzyRule> rules_;
  mutable std::vector<double> firing_;
};

}  // namespace tb
