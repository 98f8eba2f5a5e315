#include "engine/motion/dmp_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "teachbench-dmp";

json vectorJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

json quaternionJson(const Eigen::Quaterniond& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }

// rows of m (m is rows x cols) as arrays.
json rowsJson(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vectorJson(m.row(r).transpose()));
  return a;
}

json forcingJson(const ForcingTerm& f) {
  json j;
  j["mode"] = forcingModeName(f.mode());
  j["dims"] = f.dims();
  if (f.mode() == ForcingMode::kGaussian) {
    j["centers"] = vectorJson(f.centers());
    j["widths"] = vectorJson(f.widths());
    j["weights"] = rowsJson(f.weights());  // one array of bases per dimension
  } else {
    j["domain"] = vectorJson(f.rosDomain());
    j["targets"] = rowsJson(f.rosTargets().transpose());  // one array of samples per dimension
  }
  return j;
}

json gainsJson(const DmpGains& g, double tau) {
  json j;
  j["K"] = g.K;
  j["D"] = g.D;
  j["alpha"] = g.alpha;
  j["tau"] = tau;
  j["integrator"] = integratorName(g.integrator);
  return j;
}

json dmpJson(const Dmp& d) {
  json j = gainsJson(d.gains(), d.tau());
  j["start"] = vectorJson(d.start());
  j["goal"] = vectorJson(d.goal());
  j["forcing"] = forcingJson(d.forcing());
  return j;
}

json quaternionDmpJson(const QuaternionDmp& d) {
  json j = gainsJson(d.gains(), d.tau());
  j["start"] = quaternionJson(d.start());
  j["goal"] = quaternionJson(d.goal());
  j["forcing"] = forcingJson(d.forcing());
  return j;
}

// Reads typed values with errors "SOURCE: PLACE: what".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& place, const std::string& what) const {
    ThrowUserError(source_, place, what);
  }

  static std::string join(const std::string& place, const std::string& key) {
    return place.empty() ? key : place + "." + key;
  }

  const json& member(const json& obj, const std::string& key, const std::string& place) const {
    if (!obj.is_object()) fail(place.empty() ? "top level" : place, "expected a JSON object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(join(place, key), "missing");
    return *it;
  }

  double number(const json& obj, const std::string& key, const std::string& place) const {
    const json& v = member(obj, key, place);
    if (!v.is_number()) fail(join(place, key), "expected a number, got " + typeName(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(join(place, key), "expected a finite number");
    return d;
  }

  double positive(const json& obj, const std::string& key, const std::string& place) const {
    const double d = number(obj, key, place);
    if (!(d > 0.0)) fail(join(place, key), "must be > 0, got " + std::to_string(d));
    return d;
  }

  std::string string(const json& obj, const std::string& key, const std::string& place) const {
    const json& v = member(obj, key, place);
    if (!v.is_string()) fail(join(place, key), "expected a string, got " + typeName(v));
    return v.get<std::string>();
  }

  // An array of numbers; expected < 0 accepts any length.
  Eigen::VectorXd vector(const json& v, const std::string& where, Eigen::Index expected) const {
    if (!v.is_array()) fail(where, "expected an array of numbers, got " + typeName(v));
    if (expected >= 0 && static_cast<Eigen::Index>(v.size()) != expected) {
      fail(where, "expected " + std::to_string(expected) + " numbers, got " +
                      std::to_string(v.size()));
    }
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) {
        fail(where + "[" + std::to_string(i) + "]", "expected a number, got " + typeName(v[i]));
      }
      out[static_cast<Eigen::Index>(i)] = v[i].get<double>();
      if (!std::isfinite(out[static_cast<Eigen::Index>(i)])) {
        fail(where + "[" + std::to_string(i) + "]", "expected a finite number");
      }
    }
    return out;
  }

  Eigen::VectorXd vector(const json& obj, const std::string& key, const std::string& place,
                         Eigen::Index expected) const {
    return vector(member(obj, key, place), join(place, key), expected);
  }

  // An array of `rows` arrays of `cols` numbers (cols < 0: any, but equal).
  Eigen::MatrixXd rows(const json& obj, const std::string& key, const std::string& place,
                       Eigen::Index rows, Eigen::Index cols) const {
    const json& v = member(obj, key, place);
    const std::string where = join(place, key);
    if (!v.is_array()) fail(where, "expected an array of arrays, got " + typeName(v));
    if (static_cast<Eigen::Index>(v.size()) != rows) {
      fail(where, "expected " + std::to_string(rows) + " arrays (one per dimension), got " +
                      std::to_string(v.size()));
    }
    Eigen::MatrixXd out;
    for (size_t r = 0; r < v.size(); ++r) {
      Eigen::VectorXd row = vector(v[r], where + "[" + std::to_string(r) + "]", cols);
      if (r == 0) {
        cols = row.size();
        out.resize(rows, cols);
      }
      out.row(static_cast<Eigen::Index>(r)) = row.transpose();
    }
    return out;
  }

  static std::string typeName(const json& v) { return v.type_name(); }

 private:
  std::string source_;
};

DmpGains readGains(const Reader& rd, const json& j, const std::string& place, double& tau) {
  DmpGains g;
  g.K = rd.positive(j, "K", place);
  g.D = rd.number(j, "D", place);
  if (g.D < 0.0) rd.fail(Reader::join(place, "D"), "must be >= 0");
  g.alpha = rd.positive(j, "alpha", place);
  tau = rd.positive(j, "tau", place);
  const std::string integ = rd.string(j, "integrator", place);
  if (integ == "euler") g.integrator = DmpIntegrator::kEuler;
  else if (integ == "semi_implicit") g.integrator = DmpIntegrator::kSemiImplicitEuler;
  else rd.fail(Reader::join(place, "integrator"), "expected euler or semi_implicit, got '" + integ + "'");
  return g;
}

ForcingTerm readForcing(const Reader& rd, const json& parent, const std::string& parent_place,
                        int dims) {
  const json& j = rd.member(parent, "forcing", parent_place);
  const std::string place = Reader::join(parent_place, "forcing");
  const ForcingMode mode = [&] {
    const std::string m = rd.string(j, "mode", place);
    if (m == "gaussian") return ForcingMode::kGaussian;
    if (m == "ros") return ForcingMode::kRosLinear;
    rd.fail(Reader::join(place, "mode"), "expected gaussian or ros, got '" + m + "'");
  }();
  if (mode == ForcingMode::kGaussian) {
    GaussianBases b;
    b.centers = rd.vector(j, "centers", place, -1);
    if (b.centers.size() < 1) rd.fail(Reader::join(place, "centers"), "need at least 1 basis");
    b.widths = rd.vector(j, "widths", place, b.centers.size());
    for (Eigen::Index i = 0; i < b.widths.size(); ++i) {
      if (!(b.widths[i] > 0.0)) {
        rd.fail(Reader::join(place, "widths") + "[" + std::to_string(i) + "]", "must be > 0");
      }
    }
    Eigen::MatrixXd w = rd.rows(j, "weights", place, dims, b.centers.size());
    return ForcingTerm::Gaussian(b, w);
  }
  Eigen::VectorXd domain = rd.vector(j, "domain", place, -1);
  if (domain.size() < 1) rd.fail(Reader::join(place, "domain"), "need at least 1 sample");
  for (Eigen::Index i = 1; i < domain.size(); ++i) {
    if (!(domain[i] > domain[i - 1])) {
      rd.fail(Reader::join(place, "domain") + "[" + std::to_string(i) + "]",
              "must increase strictly");
    }
  }
  Eigen::MatrixXd targets = rd.rows(j, "targets", place, dims, domain.size());
  return ForcingTerm::RosLinear(domain, targets.transpose());
}

Dmp readDmp(const Reader& rd, const json& j, const std::string& place, int expected_dims) {
  double tau = 1.0;
  const DmpGains g = readGains(rd, j, place, tau);
  const Eigen::VectorXd start = rd.vector(j, "start", place, expected_dims);
  if (start.size() < 1) rd.fail(Reader::join(place, "start"), "need at least 1 dimension");
  const Eigen::VectorXd goal = rd.vector(j, "goal", place, start.size());
  ForcingTerm f = readForcing(rd, j, place, static_cast<int>(start.size()));
  return Dmp(g, start, goal, tau, std::move(f));
}

Eigen::Quaterniond readQuaternion(const Reader& rd, const json& j, const std::string& key,
                                  const std::string& place) {
  const Eigen::VectorXd q = rd.vector(j, key, place, 4);
  if (!(q.norm() > 1e-9)) rd.fail(Reader::join(place, key), "quaternion has zero norm");
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

QuaternionDmp readQuaternionDmp(const Reader& rd, const json& j, const std::string& place) {
  double tau = 1.0;
  const DmpGains g = readGains(rd, j, place, tau);
  const Eigen::Quaterniond start = readQuaternion(rd, j, "start", place);
  const Eigen::Quaterniond goal = readQuaternion(rd, j, "goal", place);
  ForcingTerm f = readForcing(rd, j, place, 3);
  return QuaternionDmp(g, start, goal, tau, std::move(f));
}

void lineColumn(const std::string& text, size_t byte, size_t& line, size_t& col) {
  line = 1;
  col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
}

}  // namespace

std::string DmpFileToJson(const DmpFile& file) {
  json j;
  j["format"] = kFormat;
  j["version"] = kDmpFileVersion;
  j["columns"] = file.columns;
  j["demo_dt"] = file.demo_dt;
  if (!file.isPose()) {
    j["type"] = "dmp";
    j["dmp"] = dmpJson(file.dmp());
  } else {
    const PoseDmp& p = file.pose();
    j["type"] = "pose";
    j["orientation_mode"] = orientationModeName(p.orientationMode());
    j["position"] = dmpJson(p.position());
    j["orientation"] = p.orientationMode() == OrientationMode::kQuaternion
                           ? quaternionDmpJson(p.orientation())
                           : dmpJson(p.components());
  }
  return j.dump(1) + "\n";
}

DmpFile DmpFileFromJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    size_t line = 0;
    size_t col = 0;
    lineColumn(text, e.byte > 0 ? e.byte - 1 : 0, line, col);
    ThrowUserError(source, "line " + std::to_string(line) + ", column " + std::to_string(col),
                   "invalid JSON (" + std::string(e.what()) + ")");
  }
  Reader rd(source);
  if (!j.is_object()) rd.fail("top level", "expected a JSON object");
  const std::string format = rd.string(j, "format", "");
  if (format != kFormat) {
    rd.fail("format", "expected '" + std::string(kFormat) + "', got '" + format + "'");
  }
  const json& version = rd.member(j, "version", "");
  if (!version.is_number_integer()) rd.fail("version", "expected an integer");
  if (version.get<long>() > kDmpFileVersion) {
    rd.fail("version", "version " + std::to_string(version.get<long>()) +
                           " is newer than this program supports (" +
                           std::to_string(kDmpFileVersion) + "); update teachbench");
  }
  if (version.get<long>() < 1) rd.fail("version", "must be >= 1");

  DmpFile file;
  const json& cols = rd.member(j, "columns", "");
  if (!cols.is_array()) rd.fail("columns", "expected an array of strings");
  for (size_t i = 0; i < cols.size(); ++i) {
    if (!cols[i].is_string()) rd.fail("columns[" + std::to_string(i) + "]", "expected a string");
    file.columns.push_back(cols[i].get<std::string>());
  }
  file.demo_dt = rd.number(j, "demo_dt", "");
  if (file.demo_dt < 0.0) rd.fail("demo_dt", "must be >= 0");

  const std::string type = rd.string(j, "type", "");
  if (type == "dmp") {
    file.model = readDmp(rd, rd.member(j, "dmp", ""), "dmp", -1);
  } else if (type == "pose") {
    const std::string mode = rd.string(j, "orientation_mode", "");
    Dmp position = readDmp(rd, rd.member(j, "position", ""), "position", 3);
    if (mode == "quaternion") {
      file.model = PoseDmp(std::move(position),
                           readQuaternionDmp(rd, rd.member(j, "orientation", ""), "orientation"));
    } else if (mode == "components") {
      file.model =
          PoseDmp(std::move(position), readDmp(rd, rd.member(j, "orientation", ""), "orientation", 4));
    } else {
      rd.fail("orientation_mode", "expected quaternion or components, got '" + mode + "'");
    }
  } else {
    rd.fail("type", "expected dmp or pose, got '" + type + "'");
  }
  if (static_cast<int>(file.columns.size()) != file.outputDims()) {
    rd.fail("columns", "expected " + std::to_string(file.outputDims()) + " names, got " +
                           std::to_string(file.columns.size()));
  }
  return file;
}

void SaveDmpFile(const std::string& path, const DmpFile& file) {
  WriteFileAtomic(path, DmpFileToJson(file));
}

DmpFile LoadDmpFile(const std::string& path) { return DmpFileFromJson(ReadFile(path), path); }

}  // namespace tb
