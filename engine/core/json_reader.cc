#include "engine/core/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {

struct JsonNode {
  JsonType type = JsonType::kNull;
  int line = 0, column = 0;  // of the value's first character
  int key_line = 0;          // members: the line of the key
  bool boolean = false;
  // numbers: the value, and the exact integer when the file wrote one
  enum class Int : uint8_t { kNone, kSigned, kUnsigned } int_kind = Int::kNone;
  double number = 0;
  int64_t i = 0;
  uint64_t u = 0;
  std::string text;                // string value
  std::string key;                 // member name (members of an object)
  std::vector<JsonNode> children;  // array elements or object members, in file order
};

struct JsonDocData {
  std::string file;
  bool lines = true;
  JsonNode root;
  // the keys asked for per object (for finish); getters are const, and a
  // script's driver block may be read by tasks on several threads
  mutable std::mutex mutex;
  mutable std::unordered_map<const JsonNode*, std::vector<std::string>> asked;
  // every key a loader named per object, read or only tested with has(): the
  // known keys an unknown key's message lists and picks the nearest from
  mutable std::unordered_map<const JsonNode*, std::vector<std::string>> named;
  mutable std::unordered_set<const JsonNode*> opaque;  // allowAnyKeys()
};

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr size_t kMaxDepth = 512;

std::string JoinList(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Printable ASCII only, so a message stays one line.
std::string Printable(const std::string& s, size_t max_chars) {
  std::string out;
  for (unsigned char c : s) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  return out;
}

json ToNlohmann(const JsonNode& n) {
  switch (n.type) {
    case JsonType::kNull: return nullptr;
    case JsonType::kBoolean: return n.boolean;
    case JsonType::kNumber:
      if (n.int_kind == JsonNode::Int::kSigned) return n.i;
      if (n.int_kind == JsonNode::Int::kUnsigned) return n.u;
      return n.number;
    case JsonType::kString: return n.text;
    case JsonType::kArray: {
      json a = json::array();
      for (const JsonNode& c : n.children) a.push_back(ToNlohmann(c));
      return a;
    }
    case JsonType::kObject: {
      json o = json::object();
      for (const JsonNode& c : n.children) o[c.key] = ToNlohmann(c);
      return o;
    }
  }
  return nullptr;
}

bool IsJsonSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
// characters of literals and numbers (true, -1.5e3, NaN)
bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.'; }

// Line and column of byte offsets, asked for in increasing order (one pass).
class LineCounter {
 public:
  LineCounter(const std::string& text, size_t start) : text_(text), off_(start) {}
  void at(size_t off, int* line, int* column) {
    if (off < off_) off_ = 0, line_ = 1, col_ = 1;
    for (; off_ < off && off_ < text_.size(); ++off_) {
      const unsigned char c = static_cast<unsigned char>(text_[off_]);
      if (c == '\n') {
        ++line_;
        col_ = 1;
      } else if ((c & 0xC0) != 0x80) {  // count characters, not UTF-8 continuation bytes
        ++col_;
      }
    }
    *line = line_;
    *column = col_;
  }

 private:
  const std::string& text_;
  size_t off_;
  int line_ = 1, col_ = 1;
};

// Builds our tree from nlohmann's SAX events. nlohmann 3.11.2 reports no
// positions to SAX handlers, so the builder finds each token itself: between
// two tokens there are only whitespace, ',' and ':', and the tokens the lexer
// accepted are well formed, so their ends are easy to find.
class Builder {
 public:
  Builder(const std::string& text, size_t start, const JsonParseOptions& options)
      : text_(text), options_(options), lines_(text, start), prev_end_(start) {}

  JsonNode root;
  std::string error_place, error_what;  // set when the parse stopped

  bool null() {
    add(JsonType::kNull);
    return true;
  }
  bool boolean(bool b) {
    add(JsonType::kBoolean)->boolean = b;
    return true;
  }
  bool number_integer(json::number_integer_t v) {
    JsonNode* n = add(JsonType::kNumber);
    n->int_kind = JsonNode::Int::kSigned;
    n->i = v;
    n->number = double(v);
    return true;
  }
  bool number_unsigned(json::number_unsigned_t v) {
    JsonNode* n = add(JsonType::kNumber);
    n->int_kind = JsonNode::Int::kUnsigned;
    n->u = v;
    n->number = double(v);
    return true;
  }
  bool number_float(json::number_float_t v, const json::string_t&) {
    add(JsonType::kNumber)->number = v;
    return true;
  }
  bool string(json::string_t& s) {
    add(JsonType::kString)->text = std::move(s);
    return true;
  }
  bool binary(json::binary_t&) { return false; }  // not produced by JSON text
  bool start_object(std::size_t) { return open(JsonType::kObject); }
  bool start_array(std::size_t) { return open(JsonType::kArray); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    const size_t start = tokenStart();
    int line = 0, col = 0;
    lines_.at(start, &line, &col);
    prev_end_ = tokenEnd(start);
    JsonNode* obj = stack_.back();
    if (const JsonNode* first = findKey(*obj, k)) {
      return stop(start, pathOf(k), "duplicate key (first given on line " + std::to_string(first->key_line) +
                                        "); keep one of them");
    }
    pending_key_ = std::move(k);
    pending_key_line_ = line;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token, const nlohmann::detail::exception& ex) {
    const size_t n = text_.size();
    if (ex.id == 406) {  // number overflow: the token is the number
      size_t off = position >= last_token.size() ? position - last_token.size() : 0;
      return stop(std::min(off, n), pathOf(),
                  "the number " + Printable(last_token, 40) +
                      " is out of range (JSON numbers here must be finite, at most about 1.8e308); write a finite number");
    }
    // the lexer stops at the character it could not use: go back to the start
    // of that word (a misspelt literal, a number, NaN or -Infinity)
    size_t off = std::min(position > 0 ? position - 1 : 0, n);
    // a cut-off literal ("tru }") fails at the character after it
    if (off > 0 && (off >= n || !IsWordChar(text_[off])) && IsWordChar(text_[off - 1]) &&
        std::string(ex.what()).find("invalid literal") != std::string::npos)
      --off;
    size_t a = off, b = off;
    if (off < n && IsWordChar(text_[off])) {
      while (a > 0 && IsWordChar(text_[a - 1])) --a;
      while (b < n && IsWordChar(text_[b])) ++b;
    }
    std::string word;
    for (size_t i = a; i < b; ++i) word += char(std::tolower(static_cast<unsigned char>(text_[i])));
    const std::string bare = word.substr(std::min(word.find_first_not_of("+-"), word.size()));
    if (bare == "nan" || bare == "inf" || bare == "infinity") {
      return stop(a, pathOf(), text_.substr(a, b - a) + " is not a JSON number; write a finite number");
    }
    off = a;
    // a string where it does not belong fails at its closing quote: name its start
    if (off > 0 && off < n && text_[off] == '"' && std::string(ex.what()).find("unexpected string") != std::string::npos) {
      size_t q = off - 1;
      while (q > 0 && !(text_[q] == '"' && text_[q - 1] != '\\')) --q;
      if (text_[q] == '"') off = q;
    }
    std::string reason = ex.what();
    if (size_t dash = reason.find(" - "); dash != std::string::npos) {
      reason = reason.substr(dash + 3);
    } else if (size_t colon = reason.rfind(": "); colon != std::string::npos) {
      reason = reason.substr(colon + 2);
    }
    // the line and column say where; nlohmann's "last read: '...'" only repeats the text
    if (size_t lr = reason.find("; last read: '"); lr != std::string::npos) {
      size_t end = reason.find("'; ", lr + 14);
      end = end == std::string::npos ? reason.size() : end + 1;
      reason.erase(lr, end - lr);
    }
    if (off >= n) reason = options_.lines ? "unexpected end of the text (is the file cut off?)" : "unexpected end of the text";
    return stop(off, "",
                "invalid JSON: " + Printable(reason, 160) + "; " +
                    (options_.hint.empty() ? std::string("check commas, quotes and brackets") : options_.hint));
  }

 private:
  size_t tokenStart() const {
    size_t p = prev_end_;
    while (p < text_.size() && (IsJsonSpace(text_[p]) || text_[p] == ',' || text_[p] == ':')) ++p;
    return p;
  }
  size_t tokenEnd(size_t p) const {
    const size_t n = text_.size();
    if (p >= n) return n;
    const char c = text_[p];
    if (c == '"') {
      size_t q = p + 1;
      while (q < n && text_[q] != '"') q += text_[q] == '\\' ? 2 : 1;
      return std::min(q + 1, n);
    }
    if (c == 't' || c == 'n') return std::min(p + 4, n);
    if (c == 'f') return std::min(p + 5, n);
    if (c == '-' || (c >= '0' && c <= '9')) {
      size_t q = p;
      while (q < n && (std::isdigit(static_cast<unsigned char>(text_[q])) || text_[q] == '-' || text_[q] == '+' ||
                       text_[q] == '.' || text_[q] == 'e' || text_[q] == 'E'))
        ++q;
      return q;
    }
    return p + 1;  // { } [ ]
  }

  const JsonNode* findKey(const JsonNode& obj, const std::string& k) {
    // big objects get an index so a hostile file with many keys stays linear
    if (obj.children.size() < 32) {
      for (const JsonNode& c : obj.children)
        if (c.key == k) return &c;
      return nullptr;
    }
    auto& index = indexes_[&obj];
    if (index.size() != obj.children.size()) {
      index.clear();
      for (size_t i = 0; i < obj.children.size(); ++i) index.emplace(obj.children[i].key, i);
    }
    auto it = index.find(k);
    return it == index.end() ? nullptr : &obj.children[it->second];
  }

  // The key path of member `member` of the open object, or (empty) of the
  // value being added: the pending key in an object, the next index in an array.
  std::string pathOf(const std::string& member = std::string()) const {
    std::string p;
    for (size_t i = 1; i < stack_.size(); ++i) {
      const JsonNode& parent = *stack_[i - 1];
      if (parent.type == JsonType::kObject) {
        p += (p.empty() ? "" : ".") + stack_[i]->key;
      } else {
        p += "[" + std::to_string(parent.children.size() - 1) + "]";
      }
    }
    if (stack_.empty()) return p;
    const JsonNode& top = *stack_.back();
    if (top.type == JsonType::kObject) {
      const std::string& name = member.empty() ? pending_key_ : member;
      if (!name.empty()) p += (p.empty() ? "" : ".") + name;
    } else {
      p += "[" + std::to_string(top.children.size()) + "]";
    }
    return p;
  }

  JsonNode* add(JsonType type) {
    const size_t start = tokenStart();
    JsonNode* n = nullptr;
    if (stack_.empty()) {
      n = &root;
    } else {
      JsonNode* parent = stack_.back();
      parent->children.emplace_back();
      n = &parent->children.back();
      if (parent->type == JsonType::kObject) {
        n->key = std::move(pending_key_);
        n->key_line = pending_key_line_;
        pending_key_.clear();
      }
    }
    n->type = type;
    lines_.at(start, &n->line, &n->column);
    prev_end_ = tokenEnd(start);
    return n;
  }

  bool open(JsonType type) {
    if (stack_.size() >= kMaxDepth) {
      return stop(tokenStart(), pathOf(), "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    JsonNode* n = add(type);
    stack_.push_back(n);
    return true;
  }

  bool close() {
    prev_end_ = tokenEnd(tokenStart());
    if (!stack_.empty()) {
      indexes_.erase(stack_.back());
      stack_.pop_back();
    }
    return true;
  }

  bool stop(size_t offset, const std::string& path, const std::string& what) {
    int line = 0, col = 0;
    lines_.at(offset, &line, &col);
    error_place = options_.lines || line > 1 ? "line " + std::to_string(line) + ", column " + std::to_string(col)
                                             : "column " + std::to_string(col);
    if (!path.empty()) error_place += ": " + path;
    error_what = what;
    return false;
  }

  const std::string& text_;
  const JsonParseOptions& options_;
  LineCounter lines_;
  size_t prev_end_;
  std::vector<JsonNode*> stack_;
  std::string pending_key_;
  int pending_key_line_ = 0;
  std::unordered_map<const JsonNode*, std::unordered_map<std::string, size_t>> indexes_;
};

std::string Quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

std::string FormatJsonNumber(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buf[40];
  if (x == std::floor(x) && std::fabs(x) < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

// ---- JsonDocument --------------------------------------------------------------------

JsonDocument JsonDocument::Parse(const std::string& text, const std::string& file, const JsonParseOptions& options) {
  JsonDocument doc;
  doc.data_ = std::make_shared<JsonDocData>();
  doc.data_->file = file;
  doc.data_->lines = options.lines;
  // nlohmann skips a UTF-8 byte order mark; so do the line counts
  const size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  if (text.find_first_not_of(" \t\r\n", start) == std::string::npos)
    ThrowUserError(file, "", "is empty; expected JSON text");
  Builder b(text, start, options);
  bool ok = false;
  try {
    ok = json::sax_parse(text, &b, json::input_format_t::json, true, false);
  } catch (const json::exception& e) {
    if (b.error_what.empty()) ThrowUserError(file, "", "invalid JSON: " + Printable(e.what(), 160));
  }
  if (!ok) {
    if (b.error_what.empty()) ThrowUserError(file, "", "invalid JSON");
    ThrowUserError(file, b.error_place, b.error_what);
  }
  doc.data_->root = std::move(b.root);
  return doc;
}

JsonDocument JsonDocument::Load(const std::string& path, const JsonParseOptions& options) {
  return Parse(ReadFile(path), path, options);
}

JsonValue JsonDocument::root() const { return JsonValue(data_, &data_->root, ""); }

const std::string& JsonDocument::file() const { return data_->file; }

JsonDocument JsonDocument::withMember(const std::vector<std::string>& keys, const JsonValue& value) const {
  if (keys.empty() || !value.valid()) throw std::invalid_argument("JsonDocument::withMember: no key or no value");
  JsonDocument out;
  out.data_ = std::make_shared<JsonDocData>();
  out.data_->file = data_->file;
  out.data_->lines = data_->lines;
  out.data_->root = data_->root;
  JsonNode* cur = &out.data_->root;
  for (size_t k = 0; k < keys.size(); ++k) {
    if (cur->type != JsonType::kObject)
      throw std::invalid_argument("JsonDocument::withMember: '" + keys[k] + "' is not inside an object");
    JsonNode* found = nullptr;
    for (JsonNode& c : cur->children)
      if (c.key == keys[k]) found = &c;
    if (k + 1 == keys.size()) {
      JsonNode copy = *value.node_;
      copy.key = keys[k];
      copy.key_line = found ? found->key_line : copy.line;
      if (found) {
        *found = std::move(copy);
      } else {
        cur->children.push_back(std::move(copy));
      }
      break;
    }
    if (!found) throw std::invalid_argument("JsonDocument::withMember: no key '" + keys[k] + "'");
    cur = found;
  }
  return out;
}

// ---- JsonValue: what and where ---------------------------------------------------------

namespace {
const JsonNode& Need(const JsonNode* n) {
  if (!n) throw std::logic_error("JsonValue: used a missing value (check valid() after find())");
  return *n;
}
}  // namespace

JsonType JsonValue::type() const { return Need(node_).type; }

const char* JsonValue::typeName() const {
  switch (type()) {
    case JsonType::kNull: return "null";
    case JsonType::kBoolean: return "boolean";
    case JsonType::kNumber: return "number";
    case JsonType::kString: return "string";
    case JsonType::kArray: return "array";
    case JsonType::kObject: return "object";
  }
  return "value";
}

int JsonValue::line() const { return node_ ? node_->line : 0; }
int JsonValue::column() const { return node_ ? node_->column : 0; }

const std::string& JsonValue::file() const {
  if (!doc_) throw std::logic_error("JsonValue: no document");
  return doc_->file;
}

const std::string& JsonValue::key() const { return Need(node_).key; }

std::string JsonValue::place() const {
  std::string s;
  if (doc_ && doc_->lines && node_) s = "line " + std::to_string(node_->line);
  if (!path_.empty()) s += (s.empty() ? "" : ": ") + path_;
  return s;
}

std::string JsonValue::place(const std::string& key) const {
  if (const JsonNode* n = isObject() ? lookup(key, false) : nullptr)
    return JsonValue(doc_, n, path_.empty() ? key : path_ + "." + key).place();
  std::string s;
  if (doc_ && doc_->lines && node_) s = "line " + std::to_string(node_->line) + ": ";
  return s + (path_.empty() ? key : path_ + "." + key);
}

void JsonValue::fail(const std::string& what) const { ThrowUserError(file(), place(), what); }

void JsonValue::fail(const std::string& key, const std::string& what) const {
  ThrowUserError(file(), place(key), what);
}

std::string JsonValue::dump() const { return ToNlohmann(Need(node_)).dump(-1, ' ', false, json::error_handler_t::replace); }

std::string JsonValue::shown() const {
  if (isNull()) return "null";
  std::string s = dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(typeName()) + " " + Printable(s, 60);
}

// ---- JsonValue: scalars -------------------------------------------------------------------

bool JsonValue::asBool() const {
  if (!isBoolean()) fail("expected true or false, got " + shown());
  return node_->boolean;
}

const std::string& JsonValue::asString() const {
  if (!isString()) fail("expected a string, got " + shown());
  return node_->text;
}

double JsonValue::asNumber() const {
  if (!isNumber()) fail("expected a number, got " + shown());
  return node_->number;
}

double JsonValue::asNumber(double lo, double hi) const {
  const double x = asNumber();
  if (!(x >= lo && x <= hi))
    fail("must be in [" + FormatJsonNumber(lo) + ", " + FormatJsonNumber(hi) + "], got " + FormatJsonNumber(x));
  return x;
}

int64_t JsonValue::asInteger(int64_t lo, int64_t hi) const {
  if (!isNumber()) fail("expected a whole number, got " + shown());
  const JsonNode& n = *node_;
  bool in_int64 = true;
  int64_t v = 0;
  if (n.int_kind == JsonNode::Int::kSigned) {
    v = n.i;
  } else if (n.int_kind == JsonNode::Int::kUnsigned) {
    in_int64 = n.u <= uint64_t(INT64_MAX);
    v = in_int64 ? int64_t(n.u) : INT64_MAX;
  } else {
    if (n.number != std::floor(n.number)) fail("expected a whole number, got " + shown());
    in_int64 = n.number >= -9.2e18 && n.number <= 9.2e18;
    v = in_int64 ? int64_t(n.number) : (n.number < 0 ? INT64_MIN : INT64_MAX);
  }
  if (!in_int64 || v < lo || v > hi) {
    const std::string got = n.int_kind == JsonNode::Int::kNone ? FormatJsonNumber(n.number) : dump();
    if (hi == INT64_MAX) fail("must be >= " + std::to_string(lo) + ", got " + got);
    if (lo == INT64_MIN) fail("must be <= " + std::to_string(hi) + ", got " + got);
    fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + got);
  }
  return v;
}

uint64_t JsonValue::asUnsigned() const {
  if (isNumber()) {
    const JsonNode& n = *node_;
    if (n.int_kind == JsonNode::Int::kUnsigned) return n.u;
    if (n.int_kind == JsonNode::Int::kSigned && n.i >= 0) return uint64_t(n.i);
    if (n.int_kind == JsonNode::Int::kNone && n.number >= 0 && n.number == std::floor(n.number) && n.number < 1.8e19)
      return uint64_t(n.number);
  }
  fail("expected a non-negative integer, got " + shown());
}

std::vector<double> JsonValue::asNumbers(size_t min_size, size_t max_size) const {
  if (!isArray()) fail("expected an array of numbers, got " + shown());
  const size_t n = node_->children.size();
  if (n < min_size || n > max_size) {
    std::string want;
    if (min_size == max_size) {
      want = std::to_string(min_size);
    } else if (max_size == SIZE_MAX) {
      want = "at least " + std::to_string(min_size);
    } else {
      want = std::to_string(min_size) + " to " + std::to_string(max_size);
    }
    fail("expected " + want + (max_size == 1 ? " number" : " numbers") + ", got " + std::to_string(n));
  }
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = child(i).asNumber();
  return out;
}

Eigen::VectorXd JsonValue::asVector(Eigen::Index size) const {
  const std::vector<double> v = size < 0 ? asNumbers() : asNumbers(size_t(size), size_t(size));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

std::vector<std::string> JsonValue::asStrings() const {
  if (!isArray()) fail("expected an array of strings, got " + shown());
  std::vector<std::string> out;
  out.reserve(node_->children.size());
  for (size_t i = 0; i < node_->children.size(); ++i) out.push_back(child(i).asString());
  return out;
}

// ---- JsonValue: arrays and objects ----------------------------------------------------------

size_t JsonValue::size() const {
  return isArray() || isObject() ? node_->children.size() : 0;
}

JsonValue JsonValue::child(size_t i) const {
  const JsonNode& c = node_->children.at(i);
  if (node_->type == JsonType::kObject) return JsonValue(doc_, &c, path_.empty() ? c.key : path_ + "." + c.key);
  return JsonValue(doc_, &c, path_ + "[" + std::to_string(i) + "]");
}

JsonValue JsonValue::operator[](size_t i) const {
  if (isObject()) mark(node_->children.at(i).key, true);
  return child(i);
}

std::vector<JsonValue> JsonValue::elements() const {
  if (!isArray()) fail("expected an array, got " + shown());
  std::vector<JsonValue> out;
  out.reserve(node_->children.size());
  for (size_t i = 0; i < node_->children.size(); ++i) out.push_back(child(i));
  return out;
}

std::vector<JsonValue> JsonValue::members() const {
  const JsonNode& o = object();
  std::vector<JsonValue> out;
  out.reserve(o.children.size());
  for (size_t i = 0; i < o.children.size(); ++i) {
    mark(o.children[i].key, true);
    out.push_back(child(i));
  }
  return out;
}

const JsonNode& JsonValue::object() const {
  if (!isObject()) fail("expected an object, got " + shown());
  return *node_;
}

void JsonValue::mark(const std::string& key, bool read) const {
  std::lock_guard<std::mutex> lock(doc_->mutex);
  for (auto* keys : {&doc_->named[node_], read ? &doc_->asked[node_] : nullptr})
    if (keys && std::find(keys->begin(), keys->end(), key) == keys->end()) keys->push_back(key);
}

const JsonNode* JsonValue::lookup(const std::string& key, bool mark_read) const {
  const JsonNode& o = object();
  mark(key, mark_read);
  for (const JsonNode& c : o.children)
    if (c.key == key) return &c;
  return nullptr;
}

bool JsonValue::has(const std::string& key) const { return isObject() && lookup(key, false) != nullptr; }

JsonValue JsonValue::find(const std::string& key) const {
  const JsonNode* n = lookup(key, true);
  return n ? JsonValue(doc_, n, path_.empty() ? key : path_ + "." + key) : JsonValue();
}

JsonValue JsonValue::get(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; this key is required");
  return v;
}

std::string JsonValue::string(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; add \"" + key + "\": \"...\"");
  return v.asString();
}

std::string JsonValue::string(const std::string& key, const std::string& fallback) const {
  JsonValue v = find(key);
  return v ? v.asString() : fallback;
}

double JsonValue::number(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; add \"" + key + "\": <number>");
  return v.asNumber();
}

double JsonValue::number(const std::string& key, double fallback) const {
  JsonValue v = find(key);
  return v ? v.asNumber() : fallback;
}

double JsonValue::number(const std::string& key, double fallback, double lo, double hi) const {
  JsonValue v = find(key);
  return v ? v.asNumber(lo, hi) : fallback;
}

double JsonValue::positive(const std::string& key) const {
  const double x = number(key);
  if (!(x > 0)) fail(key, "must be > 0, got " + FormatJsonNumber(x));
  return x;
}

int64_t JsonValue::integer(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; add \"" + key + "\": <whole number>");
  return v.asInteger();
}

int64_t JsonValue::integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) const {
  JsonValue v = find(key);
  return v ? v.asInteger(lo, hi) : fallback;
}

bool JsonValue::boolean(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; add \"" + key + "\": true or false");
  return v.asBool();
}

bool JsonValue::boolean(const std::string& key, bool fallback) const {
  JsonValue v = find(key);
  return v ? v.asBool() : fallback;
}

std::vector<std::string> JsonValue::strings(const std::string& key) const { return get(key).asStrings(); }

std::vector<double> JsonValue::numbers(const std::string& key, size_t min_size, size_t max_size) const {
  return get(key).asNumbers(min_size, max_size);
}

Eigen::Vector3d JsonValue::vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  JsonValue v = find(key);
  return v ? Eigen::Vector3d(v.asVector(3)) : fallback;
}

std::string JsonValue::resolve(const std::string& relative) const {
  const fs::path p(relative);
  return (p.is_absolute() ? p : fs::path(file()).parent_path() / p).lexically_normal().string();
}

std::string JsonValue::path(const std::string& key) const {
  JsonValue v = find(key);
  if (!v) fail(key, "missing; add \"" + key + "\": \"path/to/file\"");
  const std::string full = resolve(v.asString());
  if (!IsFile(full))
    v.fail("file not found: " + full + " (relative paths start at the folder of " +
           fs::path(file()).filename().string() + ")");
  return full;
}

void JsonValue::allowKeys(const std::vector<std::string>& keys) const {
  object();
  for (const std::string& k : keys) mark(k, true);
}

void JsonValue::allowAnyKeys() const {
  if (!node_) throw std::logic_error("JsonValue::allowAnyKeys: no value");
  std::lock_guard<std::mutex> lock(doc_->mutex);
  doc_->opaque.insert(node_);
}

void JsonValue::finish(const std::string& hint) const {
  const JsonNode& o = object();
  std::vector<std::string> asked, named;
  {
    std::lock_guard<std::mutex> lock(doc_->mutex);
    auto it = doc_->asked.find(node_);
    if (it != doc_->asked.end()) asked = it->second;
    auto nt = doc_->named.find(node_);
    if (nt != doc_->named.end()) named = nt->second;
  }
  const std::unordered_set<std::string> known(asked.begin(), asked.end());
  for (size_t i = 0; i < o.children.size(); ++i) {
    if (known.count(o.children[i].key)) continue;
    std::string what = "unknown key; ";
    if (named.empty()) {
      what += "no keys are read here; remove it";
    } else {
      const std::string near = DidYouMean(o.children[i].key, named);
      what += (near.empty() ? "" : near + " ") + "known keys here: " + JoinList(named);
    }
    if (!hint.empty()) what += " (" + hint + ")";
    child(i).fail(what);
  }
}

void JsonValue::finishAll(const std::string& hint) const {
  if (!node_) return;
  {
    std::lock_guard<std::mutex> lock(doc_->mutex);
    if (doc_->opaque.count(node_)) return;
  }
  if (node_->type == JsonType::kObject) finish(hint);
  if (node_->type != JsonType::kObject && node_->type != JsonType::kArray) return;
  for (size_t i = 0; i < node_->children.size(); ++i) {
    const JsonNode& c = node_->children[i];
    if (c.type == JsonType::kObject || c.type == JsonType::kArray) child(i).finishAll(hint);
  }
}

// ---- the one format and version check --------------------------------------------------------

int CheckFormatVersion(const JsonValue& top, const std::string& format, int current, FormatKey format_key,
                       const std::string& member) {
  std::string kind = format;  // "teachbench-dmp-session" -> "teachbench dmp session"
  std::replace(kind.begin(), kind.end(), '-', ' ');
  std::replace(kind.begin(), kind.end(), '_', ' ');
  const std::string header = std::string("{") +
                             (format_key == FormatKey::kRequired ? Quoted(member) + ": " + Quoted(format) + ", " : "") +
                             "\"version\": " + std::to_string(current) + ", ...}";
  if (!top.isObject()) top.fail("expected a JSON object " + header + ", got " + top.shown());
  if (JsonValue f = top.find(member)) {
    if (!f.isString()) f.fail("expected " + Quoted(format) + ", got " + f.shown() + "; this is not a " + kind + " file");
    if (f.asString() != format)
      f.fail("expected " + Quoted(format) + ", got " + Quoted(f.asString()) + "; this is not a " + kind + " file");
  } else if (format_key == FormatKey::kRequired) {
    top.fail(member, "missing; this is not a " + kind + " file (those start with " + header + ")");
  }
  JsonValue v = top.find("version");
  if (!v) top.fail("version", "missing; add \"version\": " + std::to_string(current));
  if (!v.isNumber() || v.asNumber() != std::floor(v.asNumber())) v.fail("expected a whole number, got " + v.shown());
  const double n = v.asNumber();
  if (n > current)
    v.fail("this file is version " + FormatJsonNumber(n) + ", newer than this teachbench reads (" +
           std::to_string(current) + "); update teachbench or save the file from the newer version in the older format");
  if (n < 1) v.fail("must be 1 or more, got " + FormatJsonNumber(n));
  return int(n);
}

int CheckFormatVersion(const JsonDocument& doc, const std::string& format, int current, FormatKey format_key) {
  return CheckFormatVersion(doc.root(), format, current, format_key);
}

}  // namespace tb
