// Reading typed fields out of a parsed JSON document with one-line errors that
// name the file and the key path ("rules.json: inputs[1].sets[0].points: expected
// 3 or 4 numbers"). Included by .cc files only (the motion and workflow file
// formats); nlohmann::json stays out of the public headers.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace tb::json_fields {

using nlohmann::json;

// "a.b", "a[3]" style key paths.
inline std::string Join(const std::string& place, const std::string& key) {
  return place.empty() ? key : place + "." + key;
}
inline std::string Index(const std::string& place, size_t i) { return place + "[" + std::to_string(i) + "]"; }

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(const std::string& place, const std::string& what) const {
    ThrowUserError(source_, place, what);
  }
  const json& member(const json& j, const std::string& key, const std::string& place) const {
    if (!j.is_object()) fail(place.empty() ? "top level" : place, "expected a JSON object");
    auto it = j.find(key);
    if (it == j.end()) fail(Join(place, key), "missing");
    return *it;
  }
  bool has(const json& j, const std::string& key) const { return j.is_object() && j.contains(key); }
  double number(const json& j, const std::string& key, const std::string& place) const {
    const json& v = member(j, key, place);
    if (!v.is_number()) fail(Join(place, key), std::string("expected a number, got ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(Join(place, key), "not a finite number");
    return d;
  }
  double positive(const json& j, const std::string& key, const std::string& place) const {
    const double d = number(j, key, place);
    if (!(d > 0.0)) fail(Join(place, key), "must be > 0, got " + std::to_string(d));
    return d;
  }
  long integer(const json& j, const std::string& key, const std::string& place) const {
    const json& v = member(j, key, place);
    if (!v.is_number_integer()) fail(Join(place, key), std::string("expected an integer, got ") + v.type_name());
    return v.get<long>();
  }
  std::string string(const json& j, const std::string& key, const std::string& place) const {
    const json& v = member(j, key, place);
    if (!v.is_string()) fail(Join(place, key), std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }
  const json& array(const json& j, const std::string& key, const std::string& place) const {
    const json& v = member(j, key, place);
    if (!v.is_array()) fail(Join(place, key), std::string("expected an array, got ") + v.type_name());
    return v;
  }
  // An array of finite numbers; `expected` < 0 accepts any length.
  std::vector<double> numbers(const json& j, const std::string& key, const std::string& place,
                              int expected) const {
    const json& v = array(j, key, place);
    const std::string where = Join(place, key);
    if (expected >= 0 && v.size() != static_cast<size_t>(expected)) {
      fail(where, "expected " + std::to_string(expected) + " numbers, got " + std::to_string(v.size()));
    }
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>())) fail(Index(where, i), "expected a finite number");
      out.push_back(v[i].get<double>());
    }
    return out;
  }
  // Checks {"format": FORMAT, "version": 1..current}.
  void header(const json& j, const std::string& format, int current_version) const {
    if (!j.is_object()) fail("top level", "expected a JSON object");
    const std::string f = string(j, "format", "");
    if (f != format) fail("format", "expected '" + format + "', got '" + f + "'");
    const long v = integer(j, "version", "");
    if (v > current_version) {
      fail("version", "version " + std::to_string(v) + " is newer than this program supports (" +
                          std::to_string(current_version) + "); update teachbench");
    }
    if (v < 1) fail("version", "must be >= 1");
  }

 private:
  std::string source_;
};

// Parses text, turning a syntax error into "SOURCE: line L, column C: invalid JSON (...)".
inline json Parse(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    size_t line = 1, col = 1;
    const size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    for (size_t i = 0; i < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    ThrowUserError(source, "line " + std::to_string(line) + ", column " + std::to_string(col),
                   "invalid JSON (" + std::string(e.what()) + ")");
  }
}

}  // namespace tb::json_fields
