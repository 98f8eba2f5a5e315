#include "engine/recording/export.h"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/version.h"
#include "engine/recording/hdf5_file.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kTimeTolerance_s = 1e-9;

bool HasTimeColumn(const StreamInfo& s) { return !s.columns.empty() && s.columns[0] == "t"; }

bool SameRate(double a, double b) {
  return a > 0 && b > 0 && std::fabs(a - b) <= 1e-12 * std::max(a, b);
}

// Time [s] of reference sample i, or NaN when the reference has no times.
double ReferenceTime(const Recording& rec, int ref, int64_t i) {
  const StreamInfo& r = rec.stream(ref);
  if (r.kind == StreamKind::kTime || HasTimeColumn(r)) return rec.data(ref)(i, 0);
  return std::numeric_limits<double>::quiet_NaN();
}

// Shortest text that reads back to the same double.
size_t FormatDouble(double v, char* out) {
  if (std::isnan(v)) {
    std::memcpy(out, "nan", 3);
    return 3;
  }
  if (std::isinf(v)) {
    if (v > 0) {
      std::memcpy(out, "inf", 3);
      return 3;
    }
    std::memcpy(out, "-inf", 4);
    return 4;
  }
  auto res = std::to_chars(out, out + 32, v);
  return static_cast<size_t>(res.ptr - out);
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// A buffered output file that reports errors as UserError naming `path`.
class OutFile {
 public:
  explicit OutFile(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
    if (!f_) ThrowUserError(path, "", std::string("cannot write: ") + std::strerror(errno));
    std::setvbuf(f_.get(), nullptr, _IOFBF, 1 << 20);
  }
  void write(const char* p, size_t n) {
    if (n > 0 && std::fwrite(p, 1, n, f_.get()) != n) fail();
  }
  void write(const std::string& s) { write(s.data(), s.size()); }
  void close() {
    if (std::fflush(f_.get()) != 0) fail();
    ::fsync(::fileno(f_.get()));
    if (std::fclose(f_.release()) != 0) fail();
  }

 private:
  [[noreturn]] void fail() {
    ThrowUserError(path_, "", std::string("write failed: ") + std::strerror(errno));
  }
  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> f_;
};

}  // namespace

bool StartsWithTime(const StreamInfo& s) { return s.kind == StreamKind::kTime || HasTimeColumn(s); }

// Inverts AlignStream's rules (see export.h).
Eigen::VectorXd StreamRowTimes(const Recording& rec, int stream) {
  const StreamInfo& s = rec.stream(stream);
  const int64_t rows = rec.data(stream).rows();
  Eigen::VectorXd t(rows);
  const int ref = ReferenceStream(rec);
  const StreamInfo& r = rec.stream(ref);
  const int64_t ref_rows = rec.data(ref).rows();
  const bool ref_has_times = (r.kind == StreamKind::kTime || HasTimeColumn(r)) && ref_rows > 0;
  // reference time of sample i, extrapolated at the reference rate past its end
  auto ref_time = [&](int64_t i) {
    if (i < ref_rows) return ReferenceTime(rec, ref, i);
    if (r.rate_hz > 0) return ReferenceTime(rec, ref, ref_rows - 1) + double(i - ref_rows + 1) / r.rate_hz;
    return std::numeric_limits<double>::quiet_NaN();
  };
  const bool by_rate = !SameRate(s.rate_hz, r.rate_hz) && s.rate_hz > 0 && r.rate_hz > 0;
  for (int64_t k = 0; k < rows; ++k) {
    if (!ref_has_times) {
      // no times recorded: time since the first row, from the stream's rate
      t[k] = s.rate_hz > 0 ? double(k) / s.rate_hz : std::numeric_limits<double>::quiet_NaN();
    } else if (by_rate) {
      // row 0 sits on reference sample 0 (as AlignStream assumes), then the stream's own rate
      t[k] = ref_time(0) + double(k) / s.rate_hz;
    } else {
      t[k] = ref_time(k);  // same rate (or unknown rates): row k is sample k
    }
  }
  return t;
}

namespace {

// `times` (one per row) becomes a leading "t [s]" column; nullptr when the
// stream starts with its own time.
void WriteStreamCsv(const std::string& path, const StreamInfo& s, const StreamData& d,
                    const Eigen::VectorXd* times) {
  OutFile f(path);
  std::string header = times ? "t [s]" : "";
  if (times && !s.columns.empty()) header += ',';
  for (size_t c = 0; c < s.columns.size(); ++c) {
    if (c > 0) header += ',';
    std::string cell = s.columns[c];
    if (!s.units[c].empty()) cell += " [" + s.units[c] + "]";
    header += CsvCell(cell);
  }
  header += '\n';
  f.write(header);
  // one row at a time through a fixed buffer: 32 bytes per number is enough
  std::vector<char> line(static_cast<size_t>(d.cols() + 1) * 33 + 2);
  for (Eigen::Index r = 0; r < d.rows(); ++r) {
    size_t p = 0;
    if (times) p += FormatDouble((*times)[r], line.data());
    for (Eigen::Index c = 0; c < d.cols(); ++c) {
      if (c > 0 || times) line[p++] = ',';
      p += FormatDouble(d(r, c), line.data() + p);
    }
    line[p++] = '\n';
    f.write(line.data(), p);
  }
  f.close();
}

void WriteMarkersCsv(const std::string& path, const std::vector<Marker>& markers) {
  OutFile f(path);
  f.write("t [s],text\n");
  char num[40];
  for (const Marker& m : markers) {
    size_t n = FormatDouble(m.t, num);
    f.write(num, n);
    f.write(",");
    // always quoted, so texts with commas or newlines survive
    std::string q = "\"";
    for (char c : m.text) {
      if (c == '"') q += '"';
      q += c;
    }
    q += "\"\n";
    f.write(q);
  }
  f.close();
}

// Complete and undamaged: every row the writer wrote is in the export.
bool ExportIsComplete(const Recording& rec) { return rec.isComplete() && !rec.truncated(); }

void ExportCsvInto(const Recording& rec, const std::string& dir) {
  fs::create_directories(dir);
  for (int i = 0; i < rec.streamCount(); ++i) {
    const StreamInfo& s = rec.stream(i);
    if (StartsWithTime(s)) {
      WriteStreamCsv(dir + "/" + s.name + ".csv", s, rec.data(i), nullptr);
    } else {
      const Eigen::VectorXd times = StreamRowTimes(rec, i);
      WriteStreamCsv(dir + "/" + s.name + ".csv", s, rec.data(i), &times);
    }
  }
  WriteMarkersCsv(dir + "/markers.csv", rec.markers());
  // The recording's meta.json, except that "complete" says what this export
  // holds: a truncated recording (a damaged stream file, exported with
  // --allow-partial) is not complete, and "truncated" says what was dropped.
  json m = json::parse(rec.metaText());
  m["complete"] = ExportIsComplete(rec);
  if (rec.truncated()) m["truncated"] = rec.truncationMessage();
  OutFile meta(dir + "/meta.json");
  meta.write(m.dump(2) + "\n");
  meta.close();
}

void FsyncPath(const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (f) ::fsync(::fileno(f.get()));
}

// "<host>.<pid>": which process made a temporary, so a later export can tell
// a dead one's leftovers (on this host) from a live one's (maybe on another
// node writing to the same shared folder).
std::string ProcessTag() {
  char host[256] = "";
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == 0) std::strcpy(host, "host");
  std::string h;
  for (const char* c = host; *c != 0; ++c) h += std::isalnum(static_cast<unsigned char>(*c)) || *c == '-' ? *c : '_';
  return h + "." + std::to_string(::getpid());
}

std::string TempName(const std::string& out) {
  return out + ".tmp." + ProcessTag();
}

// Removes OUT.tmp.<host>.<pid> and OUT.old.<host>.<pid> left by an export
// on this host that was killed (its process is gone), so a killed export
// leaves nothing behind for long. Another host's are never touched.
void RemoveStaleTemporaries(const fs::path& out) {
  std::error_code ec;
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string base = out.filename().string();
  if (base.empty() || !fs::is_directory(dir, ec)) return;
  const std::string tag = ProcessTag();
  const std::string host = tag.substr(0, tag.rfind('.') + 1);  // "<host>."
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    for (const char* kind : {".tmp.", ".old."}) {
      const std::string prefix = base + kind + host;
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string digits = name.substr(prefix.size());
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
      const pid_t pid = pid_t(std::stol(digits));
      if (pid == ::getpid()) continue;
      if (pid <= 0 || (::kill(pid, 0) != 0 && errno == ESRCH)) fs::remove_all(e.path(), ec);
    }
  }
}

// Refuses an existing PATH without overwrite; creates the parent folder.
void PrepareOutput(const std::string& out, const ExportOptions& options) {
  std::error_code ec;
  fs::path p(out);
  RemoveStaleTemporaries(p);
  bool empty_dir = fs::is_directory(p, ec) && fs::is_empty(p, ec);
  if (fs::exists(p, ec) && !empty_dir && !options.overwrite) {
    ThrowUserError(out, "", "already exists; choose another --out or allow overwriting");
  }
  if (p.has_parent_path()) {
    fs::create_directories(p.parent_path(), ec);
    if (ec) ThrowUserError(out, "", "cannot create the parent folder: " + ec.message());
  }
}

// Moves the finished temporary output into place.
void CommitOutput(const std::string& tmp, const std::string& out, bool is_dir) {
  std::error_code ec;
  if (is_dir && fs::exists(out, ec)) {
    // rename() only replaces an empty folder: move the old one aside first
    std::string old = out + ".old." + ProcessTag();
    fs::rename(out, old, ec);
    if (ec) ThrowUserError(out, "", "cannot replace: " + ec.message());
    fs::rename(tmp, out, ec);
    if (ec) {
      fs::rename(old, out);
      ThrowUserError(out, "", "cannot replace: " + ec.message());
    }
    fs::remove_all(old, ec);
    return;
  }
  fs::rename(tmp, out, ec);
  if (ec) ThrowUserError(out, "", "cannot rename the finished export into place: " + ec.message());
}

// ---------------------------------------------------------------- HDF5

StreamData HStack(const std::vector<StreamData>& parts, int64_t rows) {
  Eigen::Index cols = 0;
  for (const StreamData& p : parts) cols += p.cols();
  StreamData out(rows, cols);
  Eigen::Index c = 0;
  for (const StreamData& p : parts) {
    out.middleCols(c, p.cols()) = p;
    c += p.cols();
  }
  return out;
}

// Everything one demo holds, aligned.
struct Demo {
  int64_t samples = 0;
  StreamData states, actions;
  Eigen::VectorXd rewards;
  std::vector<StreamData> obs;
  std::vector<std::string> state_columns, action_columns;
  std::string actions_source, rewards_source;
};

Demo BuildDemo(const Recording& rec) {
  Demo d;
  d.samples = AlignedSampleCount(rec);
  std::vector<StreamData> states_q, states_v, actions;
  std::vector<std::string> cols_q, cols_v;
  Eigen::Index dof = 0;
  int reward_stream = -1;
  for (int i = 0; i < rec.streamCount(); ++i) {
    const StreamInfo& s = rec.stream(i);
    d.obs.push_back(AlignStream(rec, i, d.samples));
    auto names = [&](std::vector<std::string>* out) {
      for (const std::string& c : s.columns) out->push_back(s.name + "/" + c);
    };
    if (s.kind == StreamKind::kJointPositions) {
      states_q.push_back(d.obs.back());
      names(&cols_q);
      dof += d.obs.back().cols();
    } else if (s.kind == StreamKind::kJointVelocities) {
      states_v.push_back(d.obs.back());
      names(&cols_v);
    } else if (s.kind == StreamKind::kJointTargets) {
      actions.push_back(d.obs.back());
      names(&d.action_columns);
    }
    if (s.kind == StreamKind::kReward && reward_stream < 0) reward_stream = i;
  }
  if (reward_stream < 0) reward_stream = rec.findStream("reward");
  for (StreamData& v : states_v) states_q.push_back(std::move(v));
  d.states = HStack(states_q, d.samples);
  d.state_columns = cols_q;
  d.state_columns.insert(d.state_columns.end(), cols_v.begin(), cols_v.end());
  if (!actions.empty()) {
    d.actions = HStack(actions, d.samples);
    d.actions_source = "joint_targets streams";
  } else {
    d.actions = StreamData::Zero(d.samples, dof);
    d.actions_source = "zeros (no joint_targets stream)";
  }
  if (reward_stream >= 0) {
    const StreamInfo& s = rec.stream(reward_stream);
    int col = 0;
    for (size_t c = 0; c < s.columns.size(); ++c) {
      if (s.columns[c] == "reward") col = static_cast<int>(c);
    }
    d.rewards = d.obs[reward_stream].col(col);
    d.rewards_source = s.name + "/" + s.columns[col];
  } else {
    d.rewards = Eigen::VectorXd::Zero(d.samples);
    d.rewards_source = "zeros (no reward stream)";
  }
  return d;
}

json EnvArgs(const Recording& rec, const Demo& demo) {
  json kwargs;
  kwargs["scene"] = rec.info().scene;
  kwargs["seed"] = rec.info().seed;
  kwargs["rates_hz"] = json::object();
  for (const auto& [k, v] : rec.info().rates_hz) kwargs["rates_hz"][k] = v;
  kwargs["stream_rates_hz"] = json::object();
  for (int i = 0; i < rec.streamCount(); ++i) {
    kwargs["stream_rates_hz"][rec.stream(i).name] = rec.stream(i).rate_hz;
  }
  kwargs["program_version"] = rec.info().program_version;
  kwargs["states_layout"] =
      "joint_positions streams then joint_velocities streams, declaration order";
  kwargs["state_columns"] = demo.state_columns;
  kwargs["action_columns"] = demo.action_columns;
  json env;
  env["env_name"] = rec.info().scene;
  env["type"] = "teachbench";
  env["env_kwargs"] = kwargs;
  return env;
}

Hdf5Dataset Matrix(const std::string& name, const StreamData& m) {
  Hdf5Dataset d;
  d.name = name;
  d.rows = m.rows();
  d.cols = m.cols();
  d.f64.assign(m.data(), m.data() + m.size());  // row-major
  return d;
}

template <typename T>
Hdf5Dataset Vector(const std::string& name, Hdf5Dataset::Type type, const T& values) {
  Hdf5Dataset d;
  d.name = name;
  d.type = type;
  d.rows = static_cast<int64_t>(values.size());
  if constexpr (std::is_same_v<typename T::value_type, double>) d.f64.assign(values.begin(), values.end());
  else if constexpr (std::is_same_v<typename T::value_type, int64_t>) d.i64.assign(values.begin(), values.end());
  else d.texts.assign(values.begin(), values.end());
  return d;
}

// The robomimic layout: data/demo_N/{states, actions, rewards, dones, obs/STREAM, markers/{t, text}}.
void WriteHdf5(const std::vector<const Recording*>& recs, const std::string& path) {
  Hdf5Group root;
  root.attributes = {Hdf5String("format", "teachbench-hdf5"), Hdf5Int("version", 1),
                     Hdf5String("program_version", ProgramVersion())};
  Hdf5Group data;
  data.name = "data";
  int64_t total = 0;
  json env_args;
  for (size_t n = 0; n < recs.size(); ++n) {
    const Recording& rec = *recs[n];
    Demo demo = BuildDemo(rec);
    if (n == 0) env_args = EnvArgs(rec, demo);
    total += demo.samples;
    Hdf5Group g;
    g.name = "demo_" + std::to_string(n);
    g.attributes = {Hdf5Int("num_samples", demo.samples),
                    Hdf5String("source", rec.dir()),
                    Hdf5Int("complete", ExportIsComplete(rec) ? 1 : 0),
                    Hdf5Strings("states_columns", demo.state_columns),
                    Hdf5Strings("actions_columns", demo.action_columns),
                    Hdf5String("actions_source", demo.actions_source),
                    Hdf5String("rewards_source", demo.rewards_source)};
    g.datasets.push_back(Matrix("states", demo.states));
    g.datasets.push_back(Matrix("actions", demo.actions));
    g.datasets.push_back(Vector("rewards", Hdf5Dataset::Type::kFloat64,
                                std::vector<double>(demo.rewards.data(), demo.rewards.data() + demo.samples)));
    std::vector<int64_t> dones(static_cast<size_t>(demo.samples), 0);
    if (!dones.empty()) dones.back() = 1;
    g.datasets.push_back(Vector("dones", Hdf5Dataset::Type::kInt64, dones));
    Hdf5Group obs;
    obs.name = "obs";
    for (int i = 0; i < rec.streamCount(); ++i) {
      const StreamInfo& s = rec.stream(i);
      Hdf5Dataset ds = Matrix(s.name, demo.obs[static_cast<size_t>(i)]);
      ds.attributes = {Hdf5Strings("columns", s.columns), Hdf5Strings("units", s.units),
                       Hdf5String("kind", StreamKindName(s.kind)), Hdf5Double("rate_hz", s.rate_hz)};
      obs.datasets.push_back(std::move(ds));
    }
    g.groups.push_back(std::move(obs));
    Hdf5Group markers;
    markers.name = "markers";
    std::vector<double> mt;
    std::vector<std::string> mtext;
    for (const Marker& m : rec.markers()) {
      mt.push_back(m.t);
      mtext.push_back(m.text);
    }
    markers.datasets.push_back(Vector("t", Hdf5Dataset::Type::kFloat64, mt));
    markers.datasets.push_back(Vector("text", Hdf5Dataset::Type::kString, mtext));
    g.groups.push_back(std::move(markers));
    data.groups.push_back(std::move(g));
  }
  data.attributes = {Hdf5Int("total", total), Hdf5String("env_args", env_args.dump())};
  root.groups.push_back(std::move(data));
  WriteHdf5File(root, path);
}

// ---------------------------------------------------------------- JSON

json RecordingJson(const Recording& rec) {
  json j;
  j["source"] = rec.dir();
  j["complete"] = ExportIsComplete(rec);
  j["truncated"] = rec.truncated();
  j["meta"] = json::parse(rec.metaText());
  j["streams"] = json::array();
  for (int i = 0; i < rec.streamCount(); ++i) {
    const StreamInfo& s = rec.stream(i);
    const StreamData& d = rec.data(i);
    json js;
    js["name"] = s.name;
    js["kind"] = StreamKindName(s.kind);
    js["columns"] = s.columns;
    js["units"] = s.units;
    js["rate_hz"] = s.rate_hz;
    json rows = json::array();
    for (Eigen::Index r = 0; r < d.rows(); ++r) {
      json row = json::array();
      for (Eigen::Index c = 0; c < d.cols(); ++c) row.push_back(d(r, c));
      rows.push_back(std::move(row));
    }
    js["data"] = std::move(rows);
    j["streams"].push_back(std::move(js));
  }
  j["markers"] = json::array();
  for (const Marker& m : rec.markers()) j["markers"].push_back({{"t", m.t}, {"text", m.text}});
  return j;
}

void CheckExportable(const Recording& rec, const ExportOptions& options) {
  if (options.allow_partial) return;
  if (rec.truncated()) {
    throw UserError(rec.truncationMessage() +
                    "; export it anyway with --allow-partial (keeps the complete rows)");
  }
  if (!rec.isComplete()) {
    ThrowUserError(rec.dir(), "", "recording is incomplete (the writer stopped before closing it); "
                                  "export it anyway with --allow-partial");
  }
}

}  // namespace

ExportFormat ParseExportFormat(const std::string& name) {
  if (name == "csv") return ExportFormat::kCsv;
  if (name == "hdf5" || name == "h5") return ExportFormat::kHdf5;
  if (name == "json") return ExportFormat::kJson;
  ThrowUserError("--format", "", "unknown format '" + name + "'; use csv, hdf5 or json");
}

const char* ExportFormatName(ExportFormat format) {
  switch (format) {
    case ExportFormat::kCsv: return "csv";
    case ExportFormat::kHdf5: return "hdf5";
    case ExportFormat::kJson: return "json";
  }
  return "csv";
}

int ReferenceStream(const Recording& rec) {
  for (int i = 0; i < rec.streamCount(); ++i) {
    if (rec.stream(i).kind == StreamKind::kTime) return i;
  }
  return rec.streamCount() > 0 ? 0 : -1;
}

int64_t AlignedSampleCount(const Recording& rec) {
  int ref = ReferenceStream(rec);
  if (ref < 0) return 0;
  int64_t n = rec.data(ref).rows();
  for (int i = 0; i < rec.streamCount(); ++i) {
    if (SameRate(rec.stream(i).rate_hz, rec.stream(ref).rate_hz)) {
      n = std::min<int64_t>(n, rec.data(i).rows());
    }
  }
  return n;
}

StreamData AlignStream(const Recording& rec, int stream, int64_t samples) {
  const StreamInfo& s = rec.stream(stream);
  const StreamData& d = rec.data(stream);
  StreamData out(samples, d.cols());
  if (d.rows() == 0) {
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return out;
  }
  int ref = ReferenceStream(rec);
  const StreamInfo& r = rec.stream(ref);
  const int64_t last = d.rows() - 1;
  bool ref_has_times = r.kind == StreamKind::kTime || HasTimeColumn(r);
  if (stream == ref || SameRate(s.rate_hz, r.rate_hz)) {
    for (int64_t i = 0; i < samples; ++i) out.row(i) = d.row(std::min(i, last));
  } else if (HasTimeColumn(s) && ref_has_times) {
    int64_t j = 0;  // reference times rise, so one forward sweep suffices
    for (int64_t i = 0; i < samples; ++i) {
      double t = ReferenceTime(rec, ref, i) + kTimeTolerance_s;
      while (j < last && d(j + 1, 0) <= t) ++j;
      out.row(i) = d.row(j);
    }
  } else if (s.rate_hz > 0 && r.rate_hz > 0) {
    for (int64_t i = 0; i < samples; ++i) {
      // x >= 0; one beyond the last row (or not finite, for rates far apart) is the last row
      const double x = static_cast<double>(i) * s.rate_hz / r.rate_hz + 1e-9;
      const int64_t j = x < static_cast<double>(last) ? static_cast<int64_t>(x) : last;
      out.row(i) = d.row(j);
    }
  } else {
    for (int64_t i = 0; i < samples; ++i) out.row(i) = d.row(std::min(i, last));
  }
  return out;
}

void ExportRecordings(const std::vector<const Recording*>& recs, ExportFormat format,
                      const std::string& out, const ExportOptions& options) {
  if (recs.empty()) ThrowUserError(out, "", "no recordings given to export");
  for (const Recording* r : recs) CheckExportable(*r, options);
  PrepareOutput(out, options);
  std::string tmp = TempName(out);
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    switch (format) {
      case ExportFormat::kCsv: {
        fs::create_directories(tmp, ec);
        if (ec) ThrowUserError(out, "", "cannot create folder: " + ec.message());
        if (recs.size() == 1) {
          ExportCsvInto(*recs[0], tmp);
        } else {
          std::set<std::string> used;
          for (const Recording* r : recs) {
            std::string base = fs::path(r->dir()).lexically_normal().filename().string();
            if (base.empty() || base == "." || base == "..") base = "recording";
            std::string name = base;
            for (int k = 2; !used.insert(name).second; ++k) name = base + "_" + std::to_string(k);
            ExportCsvInto(*r, tmp + "/" + name);
          }
        }
        break;
      }
      case ExportFormat::kHdf5:
        WriteHdf5(recs, tmp);
        FsyncPath(tmp);
        break;
      case ExportFormat::kJson: {
        json j;
        j["format"] = "teachbench-export-json";
        j["version"] = 1;
        j["program_version"] = ProgramVersion();
        j["recordings"] = json::array();
        for (const Recording* r : recs) j["recordings"].push_back(RecordingJson(*r));
        OutFile f(tmp);
        f.write(j.dump() + "\n");
        f.close();
        break;
      }
    }
    CommitOutput(tmp, out, format == ExportFormat::kCsv);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

void ExportRecordings(const std::vector<std::string>& dirs, ExportFormat format,
                      const std::string& out, const ExportOptions& options) {
  std::vector<Recording> recs;
  recs.reserve(dirs.size());
  for (const std::string& d : dirs) recs.push_back(Recording::Open(d));
  std::vector<const Recording*> ptrs;
  for (const Recording& r : recs) ptrs.push_back(&r);
  ExportRecordings(ptrs, format, out, options);
}

}  // namespace tb
