#include "engine/recording/recording_format.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"

namespace tb {

namespace {

using nlohmann::json;

constexpr unsigned char kMagic[8] = {'T', 'B', 'S', 'T', 'R', 'E', 'A', 'M'};
constexpr uint32_t kByteOrderMark = 0x01020304u;

struct KindName {
  StreamKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {
    {StreamKind::kTime, "time"},
    {StreamKind::kJointPositions, "joint_positions"},
    {StreamKind::kJointVelocities, "joint_velocities"},
    {StreamKind::kJointTargets, "joint_targets"},
    {StreamKind::kLinkPoses, "link_poses"},
    {StreamKind::kContactForces, "contact_forces"},
    {StreamKind::kReward, "reward"},
    {StreamKind::kMarkers, "markers"},
    {StreamKind::kCustom, "custom"},
};

const char* JsonTypeName(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "object";
    case json::value_t::array: return "array";
    case json::value_t::string: return "string";
    case json::value_t::boolean: return "boolean";
    case json::value_t::binary: return "binary";
    case json::value_t::discarded: return "discarded";
    default: return "number";
  }
}

// Walks meta.json, naming the key path in every error.
class MetaReader {
 public:
  explicit MetaReader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    ThrowUserError(file_, "key '" + path + "'", what);
  }

  const json& need(const json& obj, const std::string& prefix, const char* key) const {
    auto it = obj.find(key);
    if (it == obj.end()) fail(join(prefix, key), "missing; this key is required");
    return *it;
  }

  void expect(const json& j, const std::string& path, bool ok, const char* type) const {
    if (!ok) fail(path, std::string("expected ") + type + ", got " + JsonTypeName(j));
  }

  std::string string(const json& obj, const std::string& prefix, const char* key) const {
    const json& j = need(obj, prefix, key);
    expect(j, join(prefix, key), j.is_string(), "string");
    return j.get<std::string>();
  }

  std::vector<std::string> strings(const json& obj, const std::string& prefix,
                                   const char* key) const {
    const json& j = need(obj, prefix, key);
    std::string path = join(prefix, key);
    expect(j, path, j.is_array(), "array");
    std::vector<std::string> out;
    for (size_t i = 0; i < j.size(); ++i) {
      expect(j[i], path + "[" + std::to_string(i) + "]", j[i].is_string(), "string");
      out.push_back(j[i].get<std::string>());
    }
    return out;
  }

  static std::string join(const std::string& prefix, const char* key) {
    return prefix.empty() ? std::string(key) : prefix + "." + key;
  }

 private:
  std::string file_;
};

void AppendJsonEscaped(std::string_view text, char* out, size_t* pos) {
  static const char kHex[] = "0123456789abcdef";
  size_t p = *pos;
  for (unsigned char c : text) {
    switch (c) {
      case '"': out[p++] = '\\'; out[p++] = '"'; break;
      case '\\': out[p++] = '\\'; out[p++] = '\\'; break;
      case '\n': out[p++] = '\\'; out[p++] = 'n'; break;
      case '\r': out[p++] = '\\'; out[p++] = 'r'; break;
      case '\t': out[p++] = '\\'; out[p++] = 't'; break;
      default:
        if (c < 0x20) {
          std::memcpy(out + p, "\\u00", 4);
          p += 4;
          out[p++] = kHex[c >> 4];
          out[p++] = kHex[c & 15];
        } else {
          out[p++] = static_cast<char>(c);
        }
    }
  }
  *pos = p;
}

}  // namespace

const char* StreamKindName(StreamKind kind) {
  for (const KindName& k : kKindNames) {
    if (k.kind == kind) return k.name;
  }
  return "custom";
}

bool ParseStreamKind(const std::string& name, StreamKind* kind) {
  for (const KindName& k : kKindNames) {
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  }
  return false;
}

bool IsValidStreamName(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string MetaToJsonText(const RecordingMeta& meta, bool with_rows) {
  json j;
  j["format"] = kRecordingFormat;
  j["version"] = kRecordingVersion;
  j["program_version"] = meta.info.program_version;
  j["created"] = meta.info.created;
  j["complete"] = meta.complete;
  j["scene"] = meta.info.scene;
  j["seed"] = meta.info.seed;
  j["rates_hz"] = json::object();
  for (const auto& [k, v] : meta.info.rates_hz) j["rates_hz"][k] = v;
  j["attributes"] = json::object();
  for (const auto& [k, v] : meta.info.attributes) j["attributes"][k] = v;
  j["streams"] = json::array();
  for (const StreamInfo& s : meta.streams) {
    json js;
    js["name"] = s.name;
    js["kind"] = StreamKindName(s.kind);
    js["file"] = s.file;
    js["columns"] = s.columns;
    js["units"] = s.units;
    if (s.rate_hz > 0) {
      js["rate_hz"] = s.rate_hz;
    } else {
      js["rate_hz"] = "event";
    }
    if (with_rows) js["rows"] = s.rows;
    j["streams"].push_back(std::move(js));
  }
  return j.dump(2) + "\n";
}

RecordingMeta ParseMetaText(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the error; turn it into a line number.
    size_t line = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    ThrowUserError(file, "line " + std::to_string(line),
                   "not valid JSON; the file is damaged (re-record or restore it)");
  }
  MetaReader r(file);
  if (!j.is_object()) ThrowUserError(file, "", "expected a JSON object at the top level");
  std::string format = r.string(j, "", "format");
  if (format != kRecordingFormat) {
    r.fail("format", "is '" + format + "', expected '" + kRecordingFormat +
                         "'; this folder is not a teachbench recording");
  }
  const json& jv = r.need(j, "", "version");
  r.expect(jv, "version", jv.is_number_integer(), "integer");
  int64_t version = jv.get<int64_t>();
  if (version > kRecordingVersion) {
    r.fail("version", "is " + std::to_string(version) + " but this teachbench (" +
                          "reads version " + std::to_string(kRecordingVersion) +
                          ") is older than the one that wrote it; update teachbench");
  }
  if (version < 1) r.fail("version", "is " + std::to_string(version) + ", expected 1");

  RecordingMeta meta;
  meta.info.program_version = r.string(j, "", "program_version");
  meta.info.created = r.string(j, "", "created");
  meta.info.scene = r.string(j, "", "scene");
  const json& jc = r.need(j, "", "complete");
  r.expect(jc, "complete", jc.is_boolean(), "boolean");
  meta.complete = jc.get<bool>();
  const json& js = r.need(j, "", "seed");
  r.expect(js, "seed", js.is_number_unsigned() || (js.is_number_integer() && js.get<int64_t>() >= 0),
           "non-negative integer");
  meta.info.seed = js.get<uint64_t>();
  const json& jr = r.need(j, "", "rates_hz");
  r.expect(jr, "rates_hz", jr.is_object(), "object");
  for (auto it = jr.begin(); it != jr.end(); ++it) {
    r.expect(it.value(), "rates_hz." + it.key(), it.value().is_number(), "number");
    meta.info.rates_hz[it.key()] = it.value().get<double>();
  }
  if (auto it = j.find("attributes"); it != j.end()) {
    r.expect(*it, "attributes", it->is_object(), "object");
    for (auto a = it->begin(); a != it->end(); ++a) {
      r.expect(a.value(), "attributes." + a.key(), a.value().is_string(), "string");
      meta.info.attributes[a.key()] = a.value().get<std::string>();
    }
  }

  const json& jss = r.need(j, "", "streams");
  r.expect(jss, "streams", jss.is_array(), "array");
  std::set<std::string> names;
  for (size_t i = 0; i < jss.size(); ++i) {
    std::string p = "streams[" + std::to_string(i) + "]";
    const json& e = jss[i];
    r.expect(e, p, e.is_object(), "object");
    StreamInfo s;
    s.name = r.string(e, p, "name");
    std::string kind = r.string(e, p, "kind");
    if (!ParseStreamKind(kind, &s.kind)) {
      r.fail(p + ".kind", "unknown kind '" + kind +
                              "', expected time, joint_positions, joint_velocities, "
                              "joint_targets, link_poses, contact_forces, reward, markers or custom");
    }
    bool markers = s.kind == StreamKind::kMarkers;
    if (markers ? s.name != kMarkersStreamName : !IsValidStreamName(s.name) ||
                                                     s.name == kMarkersStreamName) {
      r.fail(p + ".name", "'" + s.name + "' is not a valid stream name for kind " + kind +
                              " (use 1-64 of A-Z a-z 0-9 _ . -; 'markers' only for kind markers)");
    }
    if (!names.insert(s.name).second) r.fail(p + ".name", "'" + s.name + "' appears twice");
    s.file = r.string(e, p, "file");
    std::string want = markers ? std::string(kMarkersFileName) : s.name + ".bin";
    if (s.file != want) r.fail(p + ".file", "is '" + s.file + "', expected '" + want + "'");
    s.columns = r.strings(e, p, "columns");
    s.units = r.strings(e, p, "units");
    if (s.columns.empty()) r.fail(p + ".columns", "is empty; a stream needs at least one column");
    if (s.units.size() != s.columns.size()) {
      r.fail(p + ".units", "has " + std::to_string(s.units.size()) + " entries but columns has " +
                               std::to_string(s.columns.size()) + "; give one unit per column");
    }
    const json& jrate = r.need(e, p, "rate_hz");
    if (jrate.is_string() && jrate.get<std::string>() == "event") {
      s.rate_hz = 0;
    } else if (jrate.is_number() && jrate.get<double>() > 0 && std::isfinite(jrate.get<double>())) {
      s.rate_hz = jrate.get<double>();
    } else {
      r.fail(p + ".rate_hz", std::string("expected a positive number or \"event\", got ") +
                                 jrate.dump());
    }
    if (auto it = e.find("rows"); it != e.end()) {
      r.expect(*it, p + ".rows", it->is_number_integer() && it->get<int64_t>() >= 0,
               "non-negative integer");
      s.rows = it->get<int64_t>();
    } else {
      s.rows = -1;  // unknown (recording not closed)
    }
    meta.streams.push_back(std::move(s));
  }
  return meta;
}

void EncodeStreamHeader(uint32_t columns, unsigned char out[kStreamHeaderBytes]) {
  std::memset(out, 0, kStreamHeaderBytes);
  std::memcpy(out, kMagic, 8);
  uint32_t fields[4] = {kStreamFileVersion, static_cast<uint32_t>(kStreamHeaderBytes), columns,
                        kByteOrderMark};
  std::memcpy(out + 8, fields, sizeof(fields));
}

void CheckStreamHeader(const unsigned char* data, size_t size, uint32_t columns,
                       const std::string& file) {
  if (size < kStreamHeaderBytes) {
    ThrowUserError(file, "header", "file has " + std::to_string(size) + " bytes, less than the " +
                                       std::to_string(kStreamHeaderBytes) +
                                       "-byte header; the stream is damaged (re-record it)");
  }
  if (std::memcmp(data, kMagic, 8) != 0) {
    ThrowUserError(file, "header", "bad magic (not a teachbench stream file); re-record it or "
                                   "remove the stream from meta.json");
  }
  uint32_t fields[4];
  std::memcpy(fields, data + 8, sizeof(fields));
  if (fields[3] != kByteOrderMark) {
    ThrowUserError(file, "header", "written with another byte order; export it on the machine "
                                   "that recorded it");
  }
  if (fields[0] > kStreamFileVersion) {
    ThrowUserError(file, "header", "stream format version " + std::to_string(fields[0]) +
                                       " is newer than this teachbench reads (" +
                                       std::to_string(kStreamFileVersion) + "); update teachbench");
  }
  if (fields[0] < 1 || fields[1] != kStreamHeaderBytes) {
    ThrowUserError(file, "header", "bad version or header size; the stream is damaged");
  }
  if (fields[2] != columns) {
    ThrowUserError(file, "header", "has " + std::to_string(fields[2]) +
                                       " columns but meta.json lists " + std::to_string(columns) +
                                       "; meta.json and the stream do not belong together");
  }
}

size_t EncodeMarkerLine(double t, std::string_view text, char* out, size_t cap) {
  if (cap < kMaxMarkerLineBytes) return 0;
  if (text.size() > kMaxMarkerTextBytes) {
    size_t n = kMaxMarkerTextBytes;
    // step back over UTF-8 continuation bytes so a character is not split
    while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
    text = text.substr(0, n);
  }
  size_t p = 0;
  std::memcpy(out, "{\"t\":", 5);
  p = 5;
  if (std::isfinite(t)) {
    auto res = std::to_chars(out + p, out + cap, t);
    p = static_cast<size_t>(res.ptr - out);
  } else {
    std::memcpy(out + p, "null", 4);
    p += 4;
  }
  std::memcpy(out + p, ",\"text\":\"", 9);
  p += 9;
  AppendJsonEscaped(text, out, &p);
  std::memcpy(out + p, "\"}\n", 3);
  p += 3;
  return p;
}

}  // namespace tb
