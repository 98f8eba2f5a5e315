// teachbench.Dmp: a learned DMP file (plain N-D or 7-D pose), learned from
// NumPy arrays and rolled out by the functions `teachbench dmp learn` and
// `teachbench dmp rollout` call (engine/motion/dmp_cli.h).
#include <array>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_cli.h"
#include "engine/motion/dmp_io.h"
#include "python/src/common.h"

namespace tbpy {

namespace {

constexpr std::array<const char*, 7> kPoseNames = {"x", "y", "z", "qw", "qx", "qy", "qz"};

struct PyDmp {
  tb::DmpFile file;

  // A model-order vector (a pose DMP's x,y,z,qw,qx,qy,qz) in the file's column order.
  Eigen::VectorXd inColumns(const Eigen::VectorXd& model) const {
    if (!file.isPose()) return model;
    Eigen::VectorXd v(7);
    for (size_t c = 0; c < 7; ++c)
      for (size_t k = 0; k < 7; ++k)
        if (file.columns[c] == kPoseNames[k]) v[Eigen::Index(c)] = model[Eigen::Index(k)];
    return v;
  }
  std::string names() const {
    std::string s;
    for (const std::string& c : file.columns) s += (s.empty() ? "" : ",") + c;
    return s;
  }
};

std::optional<double> OptionalNumber(const py::object& v, const std::string& what) {
  if (v.is_none()) return std::nullopt;
  return ToVector(py::make_tuple(v), what, 1)[0];
}

}  // namespace

void BindDmp(py::module_& m) {
  py::class_<PyDmp> c(m, "Dmp", R"doc(
A Dynamic Movement Primitive, as `teachbench dmp learn` writes it: a plain
N-D DMP, or a 7-D pose DMP when the columns are x, y, z, qw, qx, qy, qz.

Make one with Dmp.learn(t, y, ...) or Dmp.load(path); roll it out with
rollout(); save() writes the CLI's versioned JSON file.)doc");
  c.def_static("learn", [](const py::object& t, const py::object& y, int bases, double K, const py::object& D,
                           double width, const std::string& forcing, const std::string& orientation,
                           const std::string& integrator, const py::object& columns) {
    const Eigen::VectorXd tv = ToVector(t, "Dmp.learn: t");
    const Eigen::MatrixXd ym = ToMatrix(y, "Dmp.learn: y", -1, true);
    if (ym.rows() != tv.size())
      tb::ThrowUserError("Dmp.learn", "y", "has " + std::to_string(ym.rows()) + " rows but t has " +
                                               std::to_string(tv.size()) + " samples");
    tb::CsvTable table;
    table.names.push_back("t");
    if (columns.is_none()) {
      for (Eigen::Index d = 0; d < ym.cols(); ++d) table.names.push_back("y" + std::to_string(d));
    } else {
      const auto names = columns.cast<std::vector<std::string>>();
      if (Eigen::Index(names.size()) != ym.cols())
        tb::ThrowUserError("Dmp.learn", "columns", "expected " + std::to_string(ym.cols()) + " names (one per column of y), got " +
                                                       std::to_string(names.size()));
      table.names.insert(table.names.end(), names.begin(), names.end());
    }
    table.data.resize(ym.rows(), ym.cols() + 1);
    table.data.col(0) = tv;
    table.data.rightCols(ym.cols()) = ym;
    tb::DmpLearnCliOptions o;
    o.bases = bases;
    o.K = K;
    o.D = OptionalNumber(D, "--D");
    o.width = width;
    o.forcing = forcing;
    o.orientation = orientation;
    o.integrator = integrator;
    PyDmp d;
    py::gil_scoped_release release;
    d.file = tb::LearnDmpFile(table, o, "Dmp.learn");
    return d;
  }, py::arg("t"), py::arg("y"), py::kw_only(), py::arg("bases") = 4, py::arg("K") = 100.0, py::arg("D") = py::none(),
     py::arg("width") = 1.0, py::arg("forcing") = "gaussian", py::arg("orientation") = "quaternion",
     py::arg("integrator") = "euler", py::arg("columns") = py::none(), R"doc(
Learns a DMP from a demonstration: t (N,) in s, strictly increasing; y (N, D)
(or (N,) for one dimension) in the demonstration's units.

The options are `teachbench dmp learn`'s: bases (Gaussian basis functions),
K (spring constant, 1/s^2), D (damping, 1/s; default 2 sqrt(K)), width (basis
width scale), forcing "gaussian" | "ros", orientation "quaternion" |
"components" (7-D pose demos), integrator "euler" | "semi_implicit".
columns: the names of y's columns (default y0, y1, ...); x, y, z, qw, qx, qy,
qz make a pose DMP. Equal to `dmp learn` on a CSV of the same numbers.)doc");
  c.def_static("load", [](const py::object& path) {
    PyDmp d;
    d.file = tb::LoadDmpFile(PathString(path));
    return d;
  }, py::arg("path"), "Reads a DMP file (teachbench-dmp JSON, as `dmp learn` writes). Raises teachbench.Error if broken.");
  c.def("save", [](const PyDmp& d, const py::object& path, bool overwrite) {
    const std::string p = PathString(path);
    if (!overwrite && tb::Exists(p)) tb::ThrowUserError(p, "", "exists; choose another --out or add --overwrite");
    tb::SaveDmpFile(p, d.file);
  }, py::arg("path"), py::kw_only(), py::arg("overwrite") = false,
        "Writes the CLI's DMP file (atomic); an existing file is refused unless overwrite=True (--overwrite).");
  c.def("to_json", [](const PyDmp& d) { return tb::DmpFileToJson(d.file); }, "The DMP file's JSON text.");
  c.def("rollout", [](const PyDmp& d, const py::object& dt, const py::object& tau, const py::object& start,
                      const py::object& goal, const py::object& duration) {
    tb::DmpRolloutRequest r;
    const int dims = d.file.outputDims();
    if (!start.is_none()) r.start = ToVector(start, "--start", dims, d.names());
    if (!goal.is_none()) r.goal = ToVector(goal, "--goal", dims, d.names());
    r.dt = OptionalNumber(dt, "--dt");
    r.tau = OptionalNumber(tau, "--tau");
    r.duration = OptionalNumber(duration, "--duration");
    Eigen::MatrixXd table;
    {
      py::gil_scoped_release release;
      table = tb::RolloutDmpTable(d.file, r, "Dmp.rollout");
    }
    return ToNumpy(table);
  }, py::kw_only(), py::arg("dt") = py::none(), py::arg("tau") = py::none(), py::arg("start") = py::none(),
     py::arg("goal") = py::none(), py::arg("duration") = py::none(), R"doc(
Rolls the DMP out: a float64 array (M, 1 + D), column 0 the time in s, then
the dimensions in the demonstration's column order (positions only) — the
rows `teachbench dmp rollout` writes to its CSV (which rounds them to 12
significant digits).

dt: integration step in s (default the demonstration's sample period, else
0.001); tau: duration scale in s (default as learned); start, goal: new
start and goal (D,) in column order; duration: length in s (default tau).)doc");
  c.def_property_readonly("columns", [](const PyDmp& d) { return d.file.columns; },
                          "The demonstration's column names after t.");
  c.def_property_readonly("dims", [](const PyDmp& d) { return d.file.outputDims(); }, "Output dimensions D.");
  c.def_property_readonly("is_pose", [](const PyDmp& d) { return d.file.isPose(); },
                          "True for a 7-D pose DMP (position + quaternion).");
  c.def_property_readonly("tau", [](const PyDmp& d) { return d.file.isPose() ? d.file.pose().tau() : d.file.dmp().tau(); },
                          "The demonstration's duration, s (the default rollout tau).");
  c.def_property_readonly("demo_dt", [](const PyDmp& d) { return d.file.demo_dt; },
                          "The demonstration's mean sample period, s (0: unknown).");
  c.def_property_readonly("start", [](const PyDmp& d) {
    return ToNumpy(d.inColumns(d.file.isPose() ? d.file.pose().start() : Eigen::VectorXd(d.file.dmp().start())));
  }, "The demonstration's start (D,), in column order.");
  c.def_property_readonly("goal", [](const PyDmp& d) {
    return ToNumpy(d.inColumns(d.file.isPose() ? d.file.pose().goal() : Eigen::VectorXd(d.file.dmp().goal())));
  }, "The demonstration's goal (D,), in column order.");
  c.def("__repr__", [](const PyDmp& d) {
    return "<teachbench.Dmp " + std::to_string(d.file.outputDims()) + "-D" + (d.file.isPose() ? " pose" : "") +
           " columns=" + d.names() + ">";
  });
}

}  // namespace tbpy
