#include "engine/recording/recording_format.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/core/json_reader.h"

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
  JsonParseOptions options;
  options.hint = "the file is damaged (re-record or restore it)";
  const JsonValue j = JsonDocument::Parse(text, file, options).root();
  CheckFormatVersion(j, kRecordingFormat, kRecordingVersion);

  RecordingMeta meta;
  meta.info.program_version = j.string("program_version");
  meta.info.created = j.string("created");
  meta.info.scene = j.string("scene");
  meta.complete = j.boolean("complete");
  meta.info.seed = j.get("seed").asUnsigned();
  const JsonValue jr = j.get("rates_hz");
  for (const JsonValue& r : jr.members()) meta.info.rates_hz[r.key()] = r.asNumber();
  if (JsonValue a = j.find("attributes")) {
    for (const JsonValue& v : a.members()) meta.info.attributes[v.key()] = v.asString();
  }

  const JsonValue jss = j.get("streams");
  std::set<std::string> names;
  for (const JsonValue& e : jss.elements()) {
    StreamInfo s;
    s.name = e.string("name");
    std::string kind = e.string("kind");
    if (!ParseStreamKind(kind, &s.kind)) {
      e.fail("kind", "unknown kind '" + kind +
                         "', expected time, joint_positions, joint_velocities, "
                         "joint_targets, link_poses, contact_forces, reward, markers or custom");
    }
    bool markers = s.kind == StreamKind::kMarkers;
    if (markers ? s.name != kMarkersStreamName : !IsValidStreamName(s.name) || s.name == kMarkersStreamName) {
      e.fail("name", "'" + s.name + "' is not a valid stream name for kind " + kind +
                         " (use 1-64 of A-Z a-z 0-9 _ . -; 'markers' only for kind markers)");
    }
    if (!names.insert(s.name).second) e.fail("name", "'" + s.name + "' appears twice");
    s.file = e.string("file");
    std::string want = markers ? std::string(kMarkersFileName) : s.name + ".bin";
    if (s.file != want) e.fail("file", "is '" + s.file + "', expected '" + want + "'");
    s.columns = e.strings("columns");
    s.units = e.strings("units");
    if (s.columns.empty()) e.fail("columns", "is empty; a stream needs at least one column");
    if (s.units.size() != s.columns.size()) {
      e.fail("units", "has " + std::to_string(s.units.size()) + " entries but columns has " +
                          std::to_string(s.columns.size()) + "; give one unit per column");
    }
    const JsonValue jrate = e.get("rate_hz");
    if (jrate.isString() && jrate.asString() == "event") {
      s.rate_hz = 0;
    } else if (jrate.isNumber() && jrate.asNumber() > 0) {
      s.rate_hz = jrate.asNumber();
    } else {
      jrate.fail("expected a positive number or \"event\", got " + jrate.shown());
    }
    if (JsonValue rows = e.find("rows")) {
      s.rows = rows.asInteger(0, INT64_MAX);
    } else {
      s.rows = -1;  // unknown (recording not closed)
    }
    meta.streams.push_back(std::move(s));
  }
  j.finishAll();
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
