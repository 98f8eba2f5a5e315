#include "engine/recording/recording.h"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/recording/recording_format.h"

namespace tb {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Reads DIR/<stream>.bin into `out`; returns a truncation note or "".
std::string ReadStreamFile(const std::string& path, const StreamInfo& s, bool complete,
                           StreamData* out) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) {
    ThrowUserError(path, "", std::string("cannot open: ") + std::strerror(errno) +
                                 "; the recording is missing this stream file (re-record it)");
  }
  struct stat st {};
  if (::fstat(::fileno(f.get()), &st) != 0) ThrowUserError(path, "", "cannot stat");
  size_t size = static_cast<size_t>(st.st_size);
  unsigned char header[kStreamHeaderBytes];
  size_t got = std::fread(header, 1, std::min(size, kStreamHeaderBytes), f.get());
  CheckStreamHeader(header, got, static_cast<uint32_t>(s.columns.size()), path);

  size_t row_bytes = s.columns.size() * sizeof(double);
  size_t body = size - kStreamHeaderBytes;
  int64_t rows = static_cast<int64_t>(body / row_bytes);
  size_t partial = body % row_bytes;
  std::string note;
  if (partial != 0) {
    note = path + ": last row cut off (" + std::to_string(partial) + " of " +
           std::to_string(row_bytes) + " bytes, the writer stopped mid-write); dropped it, kept " +
           std::to_string(rows) + " rows";
  }
  if (complete && s.rows >= 0 && rows != s.rows) {
    if (!note.empty()) note += "; ";
    if (rows < s.rows) {
      note += path + ": has " + std::to_string(rows) + " complete rows but meta.json says " +
             std::to_string(s.rows) + "; the file was cut short";
    } else {
      note += path + ": has " + std::to_string(rows) + " rows but meta.json says " +
             std::to_string(s.rows) + "; read only those";
      rows = s.rows;
    }
  }
  out->resize(rows, static_cast<Eigen::Index>(s.columns.size()));
  size_t want = static_cast<size_t>(rows) * row_bytes;
  if (want > 0 && std::fread(out->data(), 1, want, f.get()) != want) {
    ThrowUserError(path, "", "read failed (file changed while reading?)");
  }
  return note;
}

// Reads DIR/markers.jsonl; returns a truncation note or "".
std::string ReadMarkers(const std::string& path, std::vector<Marker>* out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";  // recordings made by other tools may have no markers
  std::string text = ReadFile(path);
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    ++line;
    size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      return path + ": last line " + std::to_string(line) +
             " cut off (the writer stopped mid-write); dropped it";
    }
    std::string_view l(text.data() + pos, nl - pos);
    pos = nl + 1;
    if (l.empty()) continue;
    // one JSON object per line: a bad line is named by its line in the file
    Marker m;
    bool ok = false;
    try {
      JsonParseOptions options;
      options.lines = false;
      const JsonValue j = JsonDocument::Parse(std::string(l), path, options).root();
      const JsonValue t = j.isObject() ? j.find("t") : JsonValue();
      const JsonValue text = j.isObject() ? j.find("text") : JsonValue();
      ok = text.isString() && (t.isNumber() || t.isNull());
      if (ok) {
        m.t = t.isNull() ? std::numeric_limits<double>::quiet_NaN() : t.asNumber();
        m.text = text.asString();
      }
    } catch (const UserError&) {
    }
    if (!ok) {
      ThrowUserError(path, "line " + std::to_string(line),
                     "expected {\"t\": seconds, \"text\": \"...\"}; fix or delete the line");
    }
    out->push_back(std::move(m));
  }
  return "";
}

}  // namespace

Recording Recording::Open(const std::string& dir) {
  Recording r;
  r.dir_ = dir;
  std::string meta_path = dir + "/meta.json";
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    ThrowUserError(dir, "", "no such recording folder");
  }
  if (::stat(meta_path.c_str(), &st) != 0) {
    ThrowUserError(meta_path, "", "missing; this folder is not a teachbench recording");
  }
  r.meta_text_ = ReadFile(meta_path);
  RecordingMeta meta = ParseMetaText(r.meta_text_, meta_path);
  r.info_ = meta.info;
  r.complete_ = meta.complete;
  for (const StreamInfo& s : meta.streams) {
    std::string path = dir + "/" + s.file;
    if (s.kind == StreamKind::kMarkers) {
      std::string note = ReadMarkers(path, &r.markers_);
      if (!note.empty()) r.truncation_.push_back(note);
      if (r.complete_ && s.rows >= 0 && static_cast<int64_t>(r.markers_.size()) < s.rows) {
        r.truncation_.push_back(path + ": has " + std::to_string(r.markers_.size()) +
                                " markers but meta.json says " + std::to_string(s.rows) +
                                "; the file was cut short");
      }
      continue;
    }
    StreamData d;
    std::string note = ReadStreamFile(path, s, r.complete_, &d);
    if (!note.empty()) r.truncation_.push_back(note);
    StreamInfo info = s;
    info.rows = d.rows();
    r.streams_.push_back(std::move(info));
    r.data_.push_back(std::move(d));
  }
  return r;
}

std::string Recording::truncationMessage() const {
  std::string out;
  for (const std::string& t : truncation_) {
    if (!out.empty()) out += "; ";
    out += t;
  }
  return out;
}

int Recording::findStream(const std::string& name) const {
  for (size_t i = 0; i < streams_.size(); ++i) {
    if (streams_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const StreamData& Recording::data(const std::string& name) const {
  int i = findStream(name);
  if (i < 0) {
    std::string names;
    for (const StreamInfo& s : streams_) names += (names.empty() ? "" : ", ") + s.name;
    ThrowUserError(dir_, "", "no stream '" + name + "' (streams: " + names + ")");
  }
  return data_[i];
}

}  // namespace tb
