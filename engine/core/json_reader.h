// Reading the JSON files we load (scenes, scripts, sessions, DMPs, zones,
// recordings, poses, ...): one parser that knows the line and column of every
// value, and typed getters whose errors are one line naming the file, the line,
// the key path and what to fix:
//
//   scene.json: line 12: camera.distance: expected a number, got string "far"
//
// Getters remember which keys of an object were asked for, so finish() (one
// object) and finishAll() (a whole file) can refuse a misspelt key, name the
// nearest known one ("did you mean 'distance'?") and list them. A key that a
// newer version of a format adds is no exception: such a file carries the
// newer version, which CheckFormatVersion refuses first. CheckFormatVersion() is the
// one check of a file's {"format", "version"} header.
//
// nlohmann-json does the lexing inside json_reader.cc; the document here is our
// own (with positions), so nlohmann stays out of every header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb {

enum class JsonType { kNull, kBoolean, kNumber, kString, kArray, kObject };

struct JsonNode;     // one parsed value (json_reader.cc)
struct JsonDocData;  // the parsed tree, the file name and the read keys

// A read-only view of one value of a parsed document: the value, its line and
// column, and its key path from the top ("objects[2].size"). Views are cheap to
// copy and keep their document alive. A default-constructed view (what find()
// gives for a missing key) is "no value": valid() is false.
//
// Member getters (has, get, find, string, number, ...) need an object and fail
// with "expected an object, got ..." otherwise. A getter with a fallback
// returns it when the key is missing; a present key of the wrong type is always
// an error. Numbers are always finite (the parser refuses 1e999 and NaN).
class JsonValue {
 public:
  JsonValue() = default;
  bool valid() const { return node_ != nullptr; }
  explicit operator bool() const { return valid(); }

  JsonType type() const;
  const char* typeName() const;  // "null", "boolean", "number", "string", "array", "object"
  bool isNull() const { return valid() && type() == JsonType::kNull; }
  bool isBoolean() const { return valid() && type() == JsonType::kBoolean; }
  bool isNumber() const { return valid() && type() == JsonType::kNumber; }
  bool isString() const { return valid() && type() == JsonType::kString; }
  bool isArray() const { return valid() && type() == JsonType::kArray; }
  bool isObject() const { return valid() && type() == JsonType::kObject; }

  // Where the value is: 1-based line and column (in characters) of its first
  // character; 0 for no value.
  int line() const;
  int column() const;
  const std::string& file() const;  // the file (or source) name given to Parse
  const std::string& keyPath() const { return path_; }  // "" at the top level
  const std::string& key() const;    // the member name in its object ("" otherwise)
  // "line 12: camera.distance" (or "line 12" at the top level; the key path
  // alone for sources without lines): the PLACE of ThrowUserError.
  std::string place() const;
  // The place of member `key` of this object: its own line when present, else
  // this object's line ("line 3: driver.tau").
  std::string place(const std::string& key) const;
  // Throws UserError "FILE: PLACE: what".
  [[noreturn]] void fail(const std::string& what) const;
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  // The value for messages: its type and (shortened) JSON, e.g. `string "far"`.
  std::string shown() const;
  // Compact JSON text of the value (keys sorted, as nlohmann::json writes it).
  std::string dump() const;

  // ---- this value as a type (else "expected a number, got string \"far\"")
  bool asBool() const;
  const std::string& asString() const;
  double asNumber() const;
  double asNumber(double lo, double hi) const;  // also "must be in [lo, hi], got x"
  // A whole number (3 or 3.0) in [lo, hi].
  int64_t asInteger(int64_t lo = INT64_MIN, int64_t hi = INT64_MAX) const;
  uint64_t asUnsigned() const;  // a whole number >= 0 (seeds)
  // An array of numbers with min_size..max_size elements.
  std::vector<double> asNumbers(size_t min_size = 0, size_t max_size = SIZE_MAX) const;
  // An array of exactly `size` numbers (any length for -1).
  Eigen::VectorXd asVector(Eigen::Index size) const;
  std::vector<std::string> asStrings() const;

  // ---- arrays and objects
  size_t size() const;                   // elements or members; 0 for scalars
  bool empty() const { return size() == 0; }
  JsonValue operator[](size_t i) const;  // element (or member) i; i < size()
  std::vector<JsonValue> elements() const;  // an array's elements (else an error)
  std::vector<JsonValue> members() const;   // an object's members in file order; all count as read

  // ---- members of an object
  // Present (does not count as read; an unknown key's message lists it as known).
  bool has(const std::string& key) const;
  JsonValue get(const std::string& key) const;   // required: "missing; this key is required"
  JsonValue find(const std::string& key) const;  // optional: no value when missing
  std::string string(const std::string& key) const;  // required
  std::string string(const std::string& key, const std::string& fallback) const;
  double number(const std::string& key) const;  // required
  double number(const std::string& key, double fallback) const;
  double number(const std::string& key, double fallback, double lo, double hi) const;
  double positive(const std::string& key) const;  // required, > 0
  int64_t integer(const std::string& key) const;  // required whole number
  int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const;
  bool boolean(const std::string& key) const;  // required
  bool boolean(const std::string& key, bool fallback) const;
  std::vector<std::string> strings(const std::string& key) const;  // required
  std::vector<double> numbers(const std::string& key, size_t min_size = 0, size_t max_size = SIZE_MAX) const;
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  // A required file path (a string), resolved against the folder of this
  // value's file (absolute paths stay); the file must exist.
  std::string path(const std::string& key) const;
  // `relative` resolved against the folder of this value's file.
  std::string resolve(const std::string& relative) const;
  // Counts keys as known without reading them (e.g. to list them in order).
  void allowKeys(const std::vector<std::string>& keys) const;
  // Marks this object (or array) as free-form: finishAll() does not look into
  // it (text kept as it is, a table of the user's own names read elsewhere).
  void allowAnyKeys() const;
  // Throws UserError naming the first member no getter asked for, with the
  // nearest known key when one is close, and listing the keys that were asked
  // for ("unknown key; did you mean 'color'? known keys here: name, color"),
  // followed by " (hint)" when a hint is given.
  void finish(const std::string& hint = "") const;
  // finish() for this value and every object inside it (members of objects,
  // elements of arrays), depth first in file order, skipping allowAnyKeys()
  // values: the one check that a file holds no key its loader did not read.
  // Call it once a loader has read everything.
  void finishAll(const std::string& hint = "") const;

 private:
  friend class JsonDocument;
  JsonValue(std::shared_ptr<const JsonDocData> doc, const JsonNode* node, std::string path)
      : doc_(std::move(doc)), node_(node), path_(std::move(path)) {}
  const JsonNode& object() const;  // this node, failing unless an object
  JsonValue child(size_t i) const;
  const JsonNode* lookup(const std::string& key, bool mark) const;
  void mark(const std::string& key, bool read) const;

  std::shared_ptr<const JsonDocData> doc_;
  const JsonNode* node_ = nullptr;
  std::string path_;
};

struct JsonParseOptions {
  // false: the text is not a file (a command-line option such as --q): places
  // name the key path only, syntax errors the column.
  bool lines = true;
  // What to do about a syntax error; default "check commas, quotes and brackets".
  std::string hint;
};

// A parsed JSON document.
class JsonDocument {
 public:
  // Parses `text`; `file` names it in messages and is the base of relative
  // paths. Throws UserError for invalid JSON ("FILE: line 3, column 14:
  // invalid JSON: ..."), numbers out of range (1e999), NaN or Infinity,
  // duplicate keys (naming both lines) and nesting deeper than 512 levels.
  static JsonDocument Parse(const std::string& text, const std::string& file, const JsonParseOptions& options = {});
  // Reads and parses a file (UserError "PATH: cannot open: ..." when missing).
  static JsonDocument Load(const std::string& path, const JsonParseOptions& options = {});

  JsonValue root() const;
  const std::string& file() const;
  // A copy of this document in which member keys[0].keys[1]...keys[n-1] holds a
  // copy of `value` (with its lines): every key but the last must name an
  // existing object; the last member is replaced or added. Throws
  // std::invalid_argument when the keys do not name such a place.
  JsonDocument withMember(const std::vector<std::string>& keys, const JsonValue& value) const;

 private:
  std::shared_ptr<JsonDocData> data_;
};

// Whether a file's "format" key must be present (formats that always wrote
// one) or may be missing (formats that started without one, e.g. scenes).
enum class FormatKey { kRequired, kOptional };

// The one check of a file's header {"format": FORMAT, "version": N} against the
// newest version this program reads; returns the file's version. Errors:
//   a missing version: 'version: missing; add "version": 1'
//   a newer version:   "line 2: version: this file is version 3, newer than this teachbench
//                       reads (1); update teachbench or save the file from the newer
//                       version in the older format"
//   another format:    'line 1: format: expected "teachbench-dmp", got "teachbench-scene";
//                       this is not a teachbench dmp file'
// `format_member` names the key that holds the format: "format", or "kind" for
// the formats that called it so (model folders, teaching sessions).
int CheckFormatVersion(const JsonValue& top, const std::string& format, int current_version,
                       FormatKey format_key = FormatKey::kRequired, const std::string& format_member = "format");
int CheckFormatVersion(const JsonDocument& doc, const std::string& format, int current_version,
                       FormatKey format_key = FormatKey::kRequired);

// A number for messages: integers without a fraction, else the shortest text
// that reads back the same ("0.1", "1e+20").
std::string FormatJsonNumber(double x);

}  // namespace tb
