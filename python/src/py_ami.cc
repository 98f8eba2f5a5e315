// teachbench.ami: workflow C's Fourier fit, DTW and factor adaptation, on
// files or NumPy arrays, through the functions `teachbench ami fit|dtw|adapt`
// call (engine/workflows/ami/ami_cli.h), with their --json as dicts.
#include <optional>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/workflows/ami/ami_cli.h"
#include "engine/workflows/ami/arm_retarget.h"
#include "engine/workflows/ami/joint_recording.h"
#include "python/src/common.h"

namespace tbpy {

namespace {

// Joint angles in memory as the recording a CSV would be: (N,) or (N, K) rad,
// a sample every 22 ms unless `t` (N,) gives the times (s; another uniform
// rate is resampled as for a file). `joints` names the columns (default q, or
// q0, q1, ...).
tb::JointRecording RecordingFromArray(const py::object& data, const py::object& t, const py::object& joints,
                                      const std::string& what) {
  const Eigen::MatrixXd angles = ToMatrix(data, what, -1, true);
  tb::CsvTable table;
  table.names.push_back("t");
  if (joints.is_none()) {
    if (angles.cols() == 1) table.names.push_back("q");
    else
      for (Eigen::Index c = 0; c < angles.cols(); ++c) table.names.push_back("q" + std::to_string(c));
  } else {
    std::vector<std::string> names = IsPath(joints) ? std::vector<std::string>{PathString(joints)}
                                                    : joints.cast<std::vector<std::string>>();
    if (Eigen::Index(names.size()) != angles.cols())
      tb::ThrowUserError(what, "joints", "expected " + std::to_string(angles.cols()) + " names (one per column), got " +
                                             std::to_string(names.size()));
    table.names.insert(table.names.end(), names.begin(), names.end());
  }
  table.data.resize(angles.rows(), angles.cols() + 1);
  if (t.is_none()) {
    for (Eigen::Index r = 0; r < angles.rows(); ++r) table.data(r, 0) = double(r) * tb::kAmiSamplePeriod;
  } else {
    table.data.col(0) = ToVector(t, what + ": t", angles.rows());
  }
  table.data.rightCols(angles.cols()) = angles;
  return tb::JointRecordingFromCsv(table, what);
}

std::optional<std::pair<double, double>> Range(const py::object& r, const std::string& what) {
  if (r.is_none()) return std::nullopt;
  const Eigen::VectorXd v = ToVector(r, what, 2, "lo, hi");
  return std::make_pair(v[0], v[1]);
}

}  // namespace

void BindAmi(py::module_& m) {
  py::module_ ami = m.def_submodule(
      "ami", "Workflow C (AMI, Taghavi et al., n.d.): Fourier fits, DTW and the shape/speed factor adaptation.");

  ami.def("fit", [](const py::object& data, const py::object& joint, int harmonics, const py::object& out,
                    const py::object& t, const py::object& joints) {
    tb::AmiFitCliOptions o;
    o.json = true;
    if (!joint.is_none()) o.joint = py::str(joint).cast<std::string>();
    o.harmonics = harmonics;
    if (!out.is_none()) o.out = PathString(out);
    if (IsPath(data)) {
      o.recording = PathString(data);
      return JsonToPy(tb::RunAmiFit(o));
    }
    return JsonToPy(tb::RunAmiFit(o, RecordingFromArray(data, t, joints, "ami.fit")));
  }, py::arg("data"), py::kw_only(), py::arg("joint") = py::none(), py::arg("harmonics") = 0,
     py::arg("out") = py::none(), py::arg("t") = py::none(), py::arg("joints") = py::none(), R"doc(
Fits a Fourier series (Taghavi et al., n.d., eq. 1) to one joint: the dict
`teachbench ami fit --json` prints (w in rad/sample, a0, a, b in rad,
harmonics, rms_residual in rad, joint, cycles, samples).

data: a recording CSV path (t, one column per joint, 22 ms samples) or joint
angles in rad, (N,) or (N, K), a sample every 22 ms (or at the times t, s);
joints names the array's columns (default q, or q0, q1, ...). joint: the
column to fit (default the widest); harmonics: 0 chooses by the residual;
out: also write the fit as a Fourier JSON.)doc");

  ami.def("dtw", [](const py::object& a, const py::object& b, const std::string& cost, const py::object& window,
                    const py::object& column) {
    tb::AmiDtwCliOptions o;
    o.json = true;
    o.cost = cost;
    o.window = window.is_none() ? -1 : window.cast<int>();
    if (!column.is_none()) o.column = py::str(column).cast<std::string>();
    o.a = IsPath(a) ? PathString(a) : "a";
    o.b = IsPath(b) ? PathString(b) : "b";
    if (IsPath(a) && IsPath(b)) return JsonToPy(tb::RunAmiDtw(o));
    const Eigen::MatrixXd ma = IsPath(a) ? tb::AmiDtwColumns(o.a, o.column) : ToMatrix(a, "a", -1, true);
    const Eigen::MatrixXd mb = IsPath(b) ? tb::AmiDtwColumns(o.b, o.column) : ToMatrix(b, "b", -1, true);
    std::string text;
    {
      py::gil_scoped_release release;
      text = tb::RunAmiDtw(o, ma, mb);
    }
    return JsonToPy(text);
  }, py::arg("a"), py::arg("b"), py::kw_only(), py::arg("cost") = "abs", py::arg("window") = py::none(),
     py::arg("column") = py::none(), R"doc(
Dynamic time warping cost between two sequences: the dict `teachbench ami
dtw --json` prints (cost, path_length, local_cost, window, samples).

a, b: CSV paths (one data column after t, or `column`) or arrays (N,) or
(N, K) (the Euclidean norm of each sample's difference); cost "abs" (sum of
|x - y|) | "squared" (sqrt of the sum of squares); window: Sakoe-Chiba
band |i - j| <= window samples (None: no band).)doc");

  ami.def("adapt", [](const py::object& default_motion, const py::object& person, const std::string& method,
                      int episodes, unsigned seed, const py::object& joint, const std::string& mode,
                      const py::object& rule, const std::string& cost, int harmonics, const std::string& scene,
                      const py::object& person_arm, double skeleton_trim, const py::object& alpha_range,
                      const py::object& w_range, const py::object& out, const py::object& progress) {
    tb::AmiAdaptCliOptions o;
    o.json = true;
    o.method = method;
    o.settings.episodes = episodes;
    o.settings.seed = seed;
    if (!joint.is_none()) o.joint = py::str(joint).cast<std::string>();
    o.mode = mode;
    if (!rule.is_none()) o.rule_path = PathString(rule);
    o.cost = cost;
    o.harmonics = harmonics;
    o.scene = scene;
    if (!person_arm.is_none()) o.person_arm = py::str(person_arm).cast<std::string>();
    o.skeleton_trim_s = skeleton_trim;
    if (auto r = Range(alpha_range, "--alpha-range")) std::tie(o.range.alpha_min, o.range.alpha_max) = *r;
    if (auto r = Range(w_range, "--w-range")) std::tie(o.range.w_min, o.range.w_max) = *r;
    if (!out.is_none()) o.out_dir = PathString(out);
    const bool default_path = IsPath(default_motion), person_path = IsPath(person);
    o.default_path = default_path ? PathString(default_motion) : "default";
    o.person_path = person_path ? PathString(person) : "person";
    // arrays: the motions in memory; files: read as the command reads them
    std::optional<tb::DefaultMotion> dm;
    std::optional<tb::JointRecording> rec;
    if (!default_path) dm = tb::DefaultMotion{RecordingFromArray(default_motion, py::none(), py::none(), "default"), {}};
    if (!person_path) rec = RecordingFromArray(person, py::none(), py::none(), "person");
    std::string text;
    RunLongCall(progress, [&](LongCallState& state) {
      o.settings.on_episode = [&state](int done, int total) {
        state.checkpoint();
        state.report(double(done) / double(total));
      };
      if (default_path && person_path) {
        text = tb::RunAmiAdapt(o);
        return;
      }
      std::optional<tb::RetargetRobot> robot;
      if ((default_path && tb::IsSkeletonPath(o.default_path)) || (person_path && tb::IsSkeletonPath(o.person_path)))
        robot = tb::LoadRetargetRobot(o.scene);
      tb::ArmRetargetOptions ro;
      ro.side = o.person_arm;
      ro.trim_s = o.skeleton_trim_s;
      if (default_path) dm = tb::LoadAmiDefaultMotion(o.default_path, robot ? &*robot : nullptr, ro);
      if (person_path) rec = tb::LoadAmiRecording(o.person_path, robot ? &*robot : nullptr, ro);
      // a skeleton's many joints: the scene's workflow joint unless joint= says (as the command)
      if (o.joint.empty() && robot && rec->column(robot->joint) >= 0) o.joint = robot->joint;
      text = tb::RunAmiAdapt(o, *dm, *rec);
    });
    return JsonToPy(text);
  }, py::arg("default"), py::arg("person"), py::kw_only(), py::arg("method") = "fast", py::arg("episodes") = 300,
     py::arg("seed") = 1, py::arg("joint") = py::none(), py::arg("mode") = "adaptive", py::arg("rule") = py::none(),
     py::arg("cost") = "abs", py::arg("harmonics") = 0, py::arg("scene") = "zeno_ami", py::arg("person_arm") = py::none(),
     py::arg("skeleton_trim") = 0.0, py::arg("alpha_range") = py::none(), py::arg("w_range") = py::none(),
     py::arg("out") = py::none(), py::arg("progress") = py::none(), R"doc(
Adapts the default motion's shape and speed factors {alpha, w'} (Taghavi et
al., n.d., eq. 2) to a person: the dict `teachbench ami adapt --json` prints
(alpha, w in rad/sample, episodic_reward in rad, dtw_default, dtw_adapted,
decrease_percent, curves for DDPG, method, joint, ...).

default: the robot's default motion, a CSV / Fourier JSON / .skeleton path
or joint angles (N,) in rad every 22 ms; person: a CSV / .skeleton path or
an array the same way. method "fast" (no training) | "ddpg" (trains
`episodes` episodes with `seed`; loads libtorch on first use); mode
"adaptive" | "instructor" (with `rule`, an instructor rule JSON); cost "abs"
| "squared"; alpha_range, w_range: (lo, hi) safe ranges; out: write
adapted.csv, adapted.json and result.json there. The GIL is released;
progress(fraction) after each DDPG episode; Ctrl-C stops it
(KeyboardInterrupt) and writes nothing.)doc");
}

}  // namespace tbpy
