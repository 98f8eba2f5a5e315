#include "engine/motion/dmp_io.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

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

// An array of `rows` arrays of `cols` numbers (cols < 0: any, but equal);
// `rows_from` says where the row count comes from ("start has 2 values").
Eigen::MatrixXd Rows(const JsonValue& obj, const std::string& key, Eigen::Index rows, Eigen::Index cols,
                     const std::string& rows_from) {
  const JsonValue v = obj.get(key);
  if (!v.isArray()) v.fail("expected an array of arrays, got " + v.shown());
  if (static_cast<Eigen::Index>(v.size()) != rows) {
    v.fail("has " + std::to_string(v.size()) + " arrays but " + rows_from + "; give one array per dimension");
  }
  Eigen::MatrixXd out;
  for (size_t r = 0; r < v.size(); ++r) {
    Eigen::VectorXd row = v[r].asVector(cols);
    if (r == 0) {
      cols = row.size();
      out.resize(rows, cols);
    }
    out.row(static_cast<Eigen::Index>(r)) = row.transpose();
  }
  return out;
}

DmpGains readGains(const JsonValue& j, double& tau) {
  DmpGains g;
  g.K = j.positive("K");
  g.D = j.number("D");
  if (g.D < 0.0) j.fail("D", "must be >= 0");
  g.alpha = j.positive("alpha");
  tau = j.positive("tau");
  const std::string integ = j.string("integrator");
  if (integ == "euler") g.integrator = DmpIntegrator::kEuler;
  else if (integ == "semi_implicit") g.integrator = DmpIntegrator::kSemiImplicitEuler;
  else j.fail("integrator", "expected euler or semi_implicit, got '" + integ + "'");
  return g;
}

// `dims`: the dimensions `dims_from` gives ("start has 2 values").
ForcingTerm readForcing(const JsonValue& parent, int dims, const std::string& dims_from) {
  const JsonValue j = parent.get("forcing");
  if (const JsonValue d = j.find("dims")) {
    const int64_t n = d.asInteger(1, 1000000);
    if (n != dims)
      d.fail("is " + std::to_string(n) + " but " + dims_from + "; make them agree (one weight row, start and goal value per dimension)");
  }
  const ForcingMode mode = [&] {
    const std::string m = j.string("mode");
    if (m == "gaussian") return ForcingMode::kGaussian;
    if (m == "ros") return ForcingMode::kRosLinear;
    j.fail("mode", "expected gaussian or ros, got '" + m + "'");
  }();
  if (mode == ForcingMode::kGaussian) {
    GaussianBases b;
    b.centers = j.get("centers").asVector(-1);
    if (b.centers.size() < 1) j.fail("centers", "need at least 1 basis");
    const JsonValue widths = j.get("widths");
    b.widths = widths.asVector(b.centers.size());
    for (Eigen::Index i = 0; i < b.widths.size(); ++i) {
      if (!(b.widths[i] > 0.0)) widths[size_t(i)].fail("must be > 0");
    }
    Eigen::MatrixXd w = Rows(j, "weights", dims, b.centers.size(), dims_from);
    return ForcingTerm::Gaussian(b, w);
  }
  const JsonValue dv = j.get("domain");
  Eigen::VectorXd domain = dv.asVector(-1);
  if (domain.size() < 1) j.fail("domain", "need at least 1 sample");
  for (Eigen::Index i = 1; i < domain.size(); ++i) {
    if (!(domain[i] > domain[i - 1])) dv[size_t(i)].fail("must increase strictly");
  }
  Eigen::MatrixXd targets = Rows(j, "targets", dims, domain.size(), dims_from);
  return ForcingTerm::RosLinear(domain, targets.transpose());
}

Dmp readDmp(const JsonValue& j, int expected_dims) {
  double tau = 1.0;
  const DmpGains g = readGains(j, tau);
  const Eigen::VectorXd start = j.get("start").asVector(expected_dims);
  if (start.size() < 1) j.fail("start", "need at least 1 dimension");
  const std::string from = "start has " + std::to_string(start.size()) + (start.size() == 1 ? " value" : " values");
  const JsonValue gv = j.get("goal");
  if (gv.isArray() && static_cast<Eigen::Index>(gv.size()) != start.size())
    gv.fail("has " + std::to_string(gv.size()) + " values but " + from + "; give both one value per dimension");
  const Eigen::VectorXd goal = gv.asVector(start.size());
  ForcingTerm f = readForcing(j, static_cast<int>(start.size()), from);
  return Dmp(g, start, goal, tau, std::move(f));
}

Eigen::Quaterniond readQuaternion(const JsonValue& j, const std::string& key) {
  const Eigen::VectorXd q = j.get(key).asVector(4);
  if (!(q.norm() > 1e-9)) j.fail(key, "quaternion has zero norm");
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}

QuaternionDmp readQuaternionDmp(const JsonValue& j) {
  double tau = 1.0;
  const DmpGains g = readGains(j, tau);
  const Eigen::Quaterniond start = readQuaternion(j, "start");
  const Eigen::Quaterniond goal = readQuaternion(j, "goal");
  ForcingTerm f = readForcing(j, 3, "an orientation has 3 dimensions (angular)");
  return QuaternionDmp(g, start, goal, tau, std::move(f));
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
  const JsonValue j = JsonDocument::Parse(text, source).root();
  CheckFormatVersion(j, kFormat, kDmpFileVersion);

  DmpFile file;
  file.columns = j.strings("columns");
  file.demo_dt = j.number("demo_dt");
  if (file.demo_dt < 0.0) j.fail("demo_dt", "must be >= 0");

  const std::string type = j.string("type");
  if (type == "dmp") {
    file.model = readDmp(j.get("dmp"), -1);
  } else if (type == "pose") {
    const std::string mode = j.string("orientation_mode");
    Dmp position = readDmp(j.get("position"), 3);
    if (mode == "quaternion") {
      file.model = PoseDmp(std::move(position), readQuaternionDmp(j.get("orientation")));
    } else if (mode == "components") {
      file.model = PoseDmp(std::move(position), readDmp(j.get("orientation"), 4));
    } else {
      j.fail("orientation_mode", "expected quaternion or components, got '" + mode + "'");
    }
  } else {
    j.fail("type", "expected dmp or pose, got '" + type + "'");
  }
  if (static_cast<int>(file.columns.size()) != file.outputDims()) {
    j.fail("columns", "expected " + std::to_string(file.outputDims()) + " names, got " +
                          std::to_string(file.columns.size()));
  }
  j.finishAll();
  return file;
}

void SaveDmpFile(const std::string& path, const DmpFile& file) {
  WriteFileAtomic(path, DmpFileToJson(file));
}

DmpFile LoadDmpFile(const std::string& path) { return DmpFileFromJson(ReadFile(path), path); }

}  // namespace tb
