#include "engine/workflows/ami/fuzzy.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

namespace tb {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "teachbench-fuzzy-rules";

std::string Names(const std::vector<FuzzySet>& sets) {
  std::string s;
  for (size_t i = 0; i < sets.size(); ++i) s += (i ? ", " : "") + sets[i].name;
  return s;
}

std::string VariableNames(const std::vector<FuzzyVariable>& vars) {
  std::string s;
  for (size_t i = 0; i < vars.size(); ++i) s += (i ? ", " : "") + vars[i].name;
  return s;
}

FuzzyVariable ReadVariable(const JsonValue& j, bool output) {
  FuzzyVariable v;
  v.name = j.string("name");
  if (v.name.empty() || v.name.find(' ') != std::string::npos) j.fail("name", "must be one word");
  const std::vector<double> range = j.numbers("range", 2, 2);
  v.min = range[0];
  v.max = range[1];
  if (!(v.min < v.max)) j.fail("range", "need min < max");
  if (j.has("scale")) v.scale = j.positive("scale");
  if (output) {
    v.default_value = j.number("default");
    if (j.has("resolution")) {
      const int64_t r = j.integer("resolution");
      if (r < 10 || r > 1'000'000) j.fail("resolution", "must be 10..1000000");
      v.resolution = static_cast<int>(r);
    }
  }
  const JsonValue sets = j.get("sets");
  if (!sets.isArray()) sets.fail("expected an array, got " + sets.shown());
  if (sets.empty()) sets.fail("need at least one set");
  std::set<std::string> seen;
  for (size_t k = 0; k < sets.size(); ++k) {
    const JsonValue sj = sets[k];
    FuzzySet s;
    s.name = sj.string("name");
    if (s.name.empty() || s.name.find(' ') != std::string::npos) sj.fail("name", "must be one word");
    if (!seen.insert(s.name).second) sj.fail("name", "duplicate set '" + s.name + "'");
    const std::string shape = sj.string("shape");
    if (shape != "triangle" && shape != "trapezoid") sj.fail("shape", "expected triangle or trapezoid, got '" + shape + "'");
    s.trapezoid = shape == "trapezoid";
    const size_t points = s.trapezoid ? 4 : 3;
    const std::vector<double> p = sj.numbers("points", points, points);
    for (size_t i = 1; i < p.size(); ++i)
      if (p[i] < p[i - 1]) sj.fail("points", "must not decrease");
    std::copy(p.begin(), p.end(), s.p);
    v.sets.push_back(s);
  }
  return v;
}

std::vector<std::string> Words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

json VariableJson(const FuzzyVariable& v, bool output) {
  json j{{"name", v.name}, {"range", {v.min, v.max}}};
  if (!output) j["scale"] = v.scale;
  if (output) {
    j["default"] = v.default_value;
    j["resolution"] = v.resolution;
  }
  json sets = json::array();
  for (const FuzzySet& s : v.sets) {
    json p = json::array();
    for (int i = 0; i < (s.trapezoid ? 4 : 3); ++i) p.push_back(s.p[i]);
    sets.push_back({{"name", s.name}, {"shape", s.trapezoid ? "trapezoid" : "triangle"}, {"points", p}});
  }
  j["sets"] = sets;
  return j;
}

}  // namespace

double FuzzySet::membership(double x) const {
  // Rising edge a..b, top b..c (a point for triangles), falling edge c..d.
  const double a = p[0], b = p[1], c = trapezoid ? p[2] : p[1], d = trapezoid ? p[3] : p[2];
  if (x < a || x > d) return 0.0;
  if (x >= b && x <= c) return 1.0;
  if (x < b) return (x - a) / (b - a);
  return (d - x) / (d - c);
}

int FuzzyVariable::set(const std::string& n) const {
  for (size_t i = 0; i < sets.size(); ++i)
    if (sets[i].name == n) return static_cast<int>(i);
  return -1;
}

int FuzzyEngine::input(const std::string& n) const {
  for (size_t i = 0; i < inputs_.size(); ++i)
    if (inputs_[i].name == n) return static_cast<int>(i);
  return -1;
}

int FuzzyEngine::output(const std::string& n) const {
  for (size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == n) return static_cast<int>(i);
  return -1;
}

FuzzyEngine FuzzyEngine::FromJson(const std::string& text, const std::string& source) {
  const JsonValue j = JsonDocument::Parse(text, source).root();
  CheckFormatVersion(j, kFormat, kFuzzyRulesVersion);
  FuzzyEngine e;
  if (j.has("description")) e.description_ = j.string("description");
  std::set<std::string> names;
  for (const char* key : {"inputs", "outputs"}) {
    const bool output = std::string(key) == "outputs";
    const JsonValue vars = j.get(key);
    if (!vars.isArray()) vars.fail("expected an array, got " + vars.shown());
    if (vars.empty()) vars.fail("need at least one variable");
    for (size_t i = 0; i < vars.size(); ++i) {
      FuzzyVariable v = ReadVariable(vars[i], output);
      if (!names.insert(v.name).second) vars[i].fail("name", "duplicate variable '" + v.name + "'");
      (output ? e.outputs_ : e.inputs_).push_back(std::move(v));
    }
  }
  const JsonValue rules = j.get("rules");
  if (!rules.isArray()) rules.fail("expected an array, got " + rules.shown());
  if (rules.empty()) rules.fail("need at least one rule");
  for (size_t r = 0; r < rules.size(); ++r) {
    const JsonValue rj = rules[r];
    const auto fail = [&rj](const std::string& what) { rj.fail(what); };
    if (!rj.isString()) fail("expected a rule as text: \"if X is A and .. then Y is B\"");
    FuzzyRule rule;
    rule.text = rj.asString();
    const std::vector<std::string> w = Words(rule.text);
    size_t k = 0;
    auto expect = [&](const char* word) {
      if (k >= w.size() || w[k] != word)
        fail(std::string("expected '") + word + "' at word " + std::to_string(k + 1) + " of '" + rule.text + "'");
      ++k;
    };
    auto term = [&](bool output) {
      if (k + 3 > w.size())
        fail("incomplete term at word " + std::to_string(k + 1) + " of '" + rule.text + "'");
      const std::vector<FuzzyVariable>& vars = output ? e.outputs_ : e.inputs_;
      const std::string& var = w[k];
      int vi = -1;
      for (size_t i = 0; i < vars.size(); ++i)
        if (vars[i].name == var) vi = static_cast<int>(i);
      if (vi < 0)
        fail(std::string("unknown ") + (output ? "output" : "input") + " '" + var + "' (" +
                           (output ? "outputs" : "inputs") + ": " + VariableNames(vars) + ")");
      ++k;
      expect("is");
      const int si = vars[static_cast<size_t>(vi)].set(w[k]);
      if (si < 0)
        fail("unknown set '" + w[k] + "' of " + (output ? "output" : "input") + " '" + var + "' (sets: " +
                           Names(vars[static_cast<size_t>(vi)].sets) + ")");
      ++k;
      return FuzzyTerm{vi, si};
    };
    expect("if");
    rule.when.push_back(term(false));
    while (k < w.size() && w[k] == "and") {
      ++k;
      rule.when.push_back(term(false));
    }
    expect("then");
    rule.then.push_back(term(true));
    while (k < w.size() && w[k] == "and") {
      ++k;
      rule.then.push_back(term(true));
    }
    if (k < w.size() && w[k] == "with") {
      ++k;
      char* end = nullptr;
      const double weight = k < w.size() ? std::strtod(w[k].c_str(), &end) : -1.0;
      if (k >= w.size() || end != w[k].c_str() + w[k].size() || !(weight >= 0.0 && weight <= 1.0))
        fail("'with' needs a weight in [0, 1]");
      rule.weight = weight;
      ++k;
    }
    if (k != w.size()) fail("unexpected '" + w[k] + "' at word " + std::to_string(k + 1) + " of '" + rule.text + "'");
    e.rules_.push_back(std::move(rule));
  }
  j.finishAll();
  e.firing_.assign(e.rules_.size(), 0.0);
  return e;
}

FuzzyEngine FuzzyEngine::Load(const std::string& path) { return FromJson(ReadFile(path), path); }

std::string FuzzyEngine::toJson() const {
  json j{{"format", kFormat}, {"version", kFuzzyRulesVersion}};
  if (!description_.empty()) j["description"] = description_;
  json in = json::array(), out = json::array(), rules = json::array();
  for (const FuzzyVariable& v : inputs_) in.push_back(VariableJson(v, false));
  for (const FuzzyVariable& v : outputs_) out.push_back(VariableJson(v, true));
  for (const FuzzyRule& r : rules_) rules.push_back(r.text);
  j["inputs"] = in;
  j["outputs"] = out;
  j["rules"] = rules;
  return j.dump(1) + "\n";
}

void FuzzyEngine::infer(const double* crisp, double* result) const {
  firing_.resize(rules_.size());
  for (size_t r = 0; r < rules_.size(); ++r) {
    double s = rules_[r].weight;
    for (const FuzzyTerm& t : rules_[r].when) {
      const FuzzyVariable& v = inputs_[static_cast<size_t>(t.variable)];
      const double x = std::clamp(crisp[t.variable] / v.scale, v.min, v.max);
      s = std::min(s, v.sets[static_cast<size_t>(t.set)].membership(x));
    }
    firing_[r] = s;
  }
  for (size_t o = 0; o < outputs_.size(); ++o) {
    const FuzzyVariable& v = outputs_[o];
    const double dx = (v.max - v.min) / v.resolution;
    double num = 0.0, den = 0.0;
    for (int k = 0; k < v.resolution; ++k) {
      const double x = v.min + (k + 0.5) * dx;
      double mu = 0.0;  // max over rules of min(firing, set(x))
      for (size_t r = 0; r < rules_.size(); ++r) {
        if (!(firing_[r] > mu)) continue;
        for (const FuzzyTerm& t : rules_[r].then)
          if (static_cast<size_t>(t.variable) == o)
            mu = std::max(mu, std::min(firing_[r], v.sets[static_cast<size_t>(t.set)].membership(x)));
      }
      num += x * mu;
      den += mu;
    }
    result[o] = den > 0.0 ? num / den : v.default_value;
  }
}

std::vector<double> FuzzyEngine::infer(const std::vector<double>& crisp) const {
  if (crisp.size() != inputs_.size()) throw std::invalid_argument("FuzzyEngine::infer: one value per input");
  std::vector<double> out(outputs_.size());
  infer(crisp.data(), out.data());
  return out;
}

}  // namespace tb
