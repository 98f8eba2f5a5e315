#include "engine/workflows/ami/instructor.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

namespace tb {
namespace {
constexpr const char* kFormat = "teachbench-ami-instructor";
}  // namespace

void InstructorRule::validate(const std::string& source) const {
  if (!(step > 0.0) || step > 10.0) ThrowUserError(source, "step", "must be in (0, 10]");
  if (!(max_level >= 0.0) || max_level > 10.0) ThrowUserError(source, "max_level", "must be in [0, 10]");
  if (!(raise_below >= 0.0)) ThrowUserError(source, "raise_below", "must be >= 0");
  if (!(lower_above > raise_below)) ThrowUserError(source, "lower_above", "must be greater than raise_below");
  if (patience < 1 || patience > 1000) ThrowUserError(source, "patience", "must be 1..1000");
}

std::string InstructorRuleToJson(const InstructorRule& r) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kInstructorRuleVersion;
  j["step"] = r.step;
  j["max_level"] = r.max_level;
  j["raise_below"] = r.raise_below;
  j["lower_above"] = r.lower_above;
  j["patience"] = r.patience;
  return j.dump(1) + "\n";
}

InstructorRule InstructorRuleFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = JsonDocument::Parse(text, source).root();
  CheckFormatVersion(j, kFormat, kInstructorRuleVersion);
  InstructorRule r;
  r.step = j.number("step");
  r.max_level = j.number("max_level");
  r.raise_below = j.number("raise_below");
  r.lower_above = j.number("lower_above");
  const int64_t patience = j.integer("patience");
  if (patience < 1 || patience > 1000) j.fail("patience", "must be 1..1000");
  r.patience = static_cast<int>(patience);
  j.finishAll();
  r.validate(source);
  return r;
}

InstructorRule LoadInstructorRule(const std::string& path) { return InstructorRuleFromJson(ReadFile(path), path); }

const char* InstructorDecisionName(InstructorDecision d) {
  switch (d) {
    case InstructorDecision::kRaise: return "raise";
    case InstructorDecision::kLower: return "lower";
    default: return "hold";
  }
}

double NormalisedCycleCost(double dtw_cost, int samples, double range) {
  return dtw_cost / (std::max(samples, 1) * std::max(range, 1e-12));
}

InstructorMode::InstructorMode(const InstructorRule& rule, Factors person, Factors default_factors, SafeRange range)
    : rule_(rule), person_(person), default_(default_factors), range_(range) {}

Factors InstructorMode::factorsAt(double level) const {
  Factors f;
  f.alpha = std::clamp(person_.alpha + level * (default_.alpha - person_.alpha), range_.alpha_min, range_.alpha_max);
  f.w = std::clamp(person_.w + level * (default_.w - person_.w), range_.w_min, range_.w_max);
  return f;
}

InstructorDecision InstructorMode::assess(double c) {
  if (c >= rule_.lower_above) {
    good_in_a_row_ = 0;
    if (level_ <= 0.0) return InstructorDecision::kHold;
    level_ = std::max(0.0, level_ - rule_.step);
    return InstructorDecision::kLower;
  }
  if (c <= rule_.raise_below) {
    if (++good_in_a_row_ >= rule_.patience && level_ < rule_.max_level) {
      good_in_a_row_ = 0;
      level_ = std::min(rule_.max_level, level_ + rule_.step);
      return InstructorDecision::kRaise;
    }
    return InstructorDecision::kHold;
  }
  good_in_a_row_ = 0;
  return InstructorDecision::kHold;
}

}  // namespace tb
