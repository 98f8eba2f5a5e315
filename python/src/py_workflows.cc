// teachbench.bed_bathing, teachbench.replay, teachbench.teachme and
// teachbench.skeleton: the functions `teachbench dmp run`, `replay`,
// `teachme score|pretrain|evaluate` and `skeleton info|calibrate` call, with
// their JSON as dicts. Long calls run through RunLongCall (common.h).
#include <cstdlib>
#include <memory>

#include "engine/core/error.h"
#include "engine/motion/dmp_pose.h"
#include "engine/motion/forcing_term.h"
#include "engine/runner/replay_sweep.h"
#include "engine/runner/script.h"
#include "engine/runner/sweep_summary.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/bed_bathing/physics.h"
#include "engine/workflows/bed_bathing/report.h"
#include "engine/workflows/bed_bathing/task.h"
#include "engine/workflows/teachme/teachme_cli.h"
#include "python/src/common.h"

#include <pybind11/eval.h>

namespace tbpy {

namespace {

// The teachbench executable replay's worker processes run (`replay-one`).
std::string TeachbenchExe() {
  if (const char* env = std::getenv("TB_TEACHBENCH_EXE")) return env;
  return TB_TEACHBENCH_EXE;
}

py::handle g_run_failed;  // teachbench.RunFailed (a reference kept for the process)

[[noreturn]] void RaiseRunFailed(const std::string& message, const py::object& result) {
  PyErr_SetObject(g_run_failed.ptr(), py::make_tuple(message, result).ptr());
  throw py::error_already_set();
}

// ---- bed bathing ------------------------------------------------------------

py::object RunBedBathingPy(double tau, const py::object& arm, const std::string& physics, const py::object& zones,
                           const py::object& out, bool overwrite, const py::object& scene, const py::object& session,
                           double force_limit, bool compliance, bool approach, const py::object& demo,
                           const py::object& pairs, const std::string& forcing, int bases,
                           const std::string& orientation, bool align_demo, const py::object& skin_stiffness,
                           const py::object& skin_damping, const py::object& progress) {
  tb::BedBathingRunOptions o;
  o.scene = scene.is_none() ? "" : PathString(scene);  // "": bed_bathing, or the session's scene
  if (!session.is_none()) {
    o.session_path = PathString(session);
    // what the session sets cannot be given too (`dmp run --session` refuses the same)
    const tb::BedBathingRunOptions defaults;
    const std::vector<std::pair<const char*, bool>> given = {
        {"--tau", tau != defaults.tau_scale},           {"--zones", !zones.is_none()},
        {"--force-limit", force_limit != defaults.force_limit_N}, {"--no-compliance", !compliance},
        {"--no-approach", !approach},                   {"--demo", !demo.is_none()},
        {"--pairs", !pairs.is_none()},                  {"--forcing", forcing != "gaussian"},
        {"--bases", bases != defaults.plan.dmp.bases},  {"--orientation", orientation != "quaternion"},
        {"--no-align-demo", !align_demo}};
    for (const auto& [opt, set] : given)
      if (set)
        tb::ThrowUserError(opt, "", std::string("cannot be combined with --session (the session sets it; edit it in ") +
                                        "the DMP panel or the file)");
  }
  o.tau_scale = tau;
  if (!arm.is_none()) o.arm = py::str(arm).cast<std::string>();
  if (!zones.is_none()) o.zones_path = PathString(zones);
  o.force_limit_N = force_limit;
  o.compliance = compliance;
  o.approach = approach;
  if (!demo.is_none()) o.demo_path = PathString(demo);
  if (!pairs.is_none()) o.pairs_path = PathString(pairs);
  o.plan.dmp.forcing = tb::ParseForcingMode(forcing, "--forcing", "");
  o.plan.dmp.bases = bases;
  o.plan.orientation = tb::ParseOrientationMode(orientation, "--orientation", "");
  o.plan.align_demo = align_demo;
  if (!skin_stiffness.is_none()) {
    o.skin_stiffness_N_m = ToVector(py::make_tuple(skin_stiffness), "--skin-stiffness", 1)[0];
    if (o.skin_stiffness_N_m < 0) tb::ThrowUserError("--skin-stiffness", "", "must be >= 0 N/m");
  }
  if (!skin_damping.is_none()) {
    o.skin_damping_N_s_m = ToVector(py::make_tuple(skin_damping), "--skin-damping", 1)[0];
    if (o.skin_damping_N_s_m < 0) tb::ThrowUserError("--skin-damping", "", "must be >= 0 N s/m");
  }
  o.physics = tb::ParseBedBathingPhysics(physics, "--physics", "");
  if (!out.is_none()) o.recording_dir = PathString(out);
  o.overwrite_recording = overwrite;
  tb::BedBathingResult r;
  RunLongCall(progress, [&](LongCallState& state) {
    tb::ReplayRunOptions ro;
    ro.cancel = state.cancelFlag();
    ro.progress = [&state](double f) { state.report(f); };
    r = tb::RunBedBathing(o, ro);
  });
  py::object result = JsonToPy(tb::BedBathingRunResultToJson(r));
  if (!r.outcome.ok()) RaiseRunFailed("run failed: " + r.outcome.reason(), result);
  return result;
}

// ---- replay -----------------------------------------------------------------

py::object ReplayPy(const py::object& scripts, const py::object& out, const py::object& jobs, bool overwrite,
                    const py::object& progress) {
  std::vector<std::string> paths;
  if (IsPath(scripts)) {
    paths.push_back(PathString(scripts));
  } else {
    for (const py::handle& s : scripts) paths.push_back(PathString(s));
  }
  if (paths.empty()) tb::ThrowUserError("replay", "SCRIPT", "give at least one script");
  tb::ReplaySweepOptions so;
  so.out = PathString(out);
  so.overwrite = overwrite;
  if (!jobs.is_none()) {
    so.jobs = jobs.cast<int>();
    if (so.jobs < 1) tb::ThrowUserError("--jobs", "", "must be >= 1");
  }
  so.worker_exe = TeachbenchExe();
  tb::SweepSummary summary;
  RunLongCall(progress, [&](LongCallState& state) {
    std::vector<tb::ReplayScript> runs;
    for (const std::string& p : paths)
      for (tb::ReplayScript& s : tb::LoadReplayScript(p)) runs.push_back(std::move(s));
    std::vector<double> fraction(runs.size(), 0.0);
    auto report = [&state, &fraction](int run, double f) {
      fraction[size_t(run)] = f;
      double sum = 0;
      for (double x : fraction) sum += x;
      state.report(sum / double(fraction.size()));
    };
    so.progress = report;
    so.on_done = [&report](int run) { report(run, 1.0); };
    so.cancel = state.cancelFlag();
    summary = tb::RunReplaySweep(runs, so).summary;
  });
  return JsonToPy(tb::SweepSummaryToJson(summary));
}

// ---- skeleton ---------------------------------------------------------------

struct PyClip {
  std::string path;
  tb::SkeletonClip clip;
  std::unique_ptr<tb::CalibratedClip> calibrated;  // made on first use

  const tb::CalibratedClip& cal() {
    if (!calibrated) calibrated = std::make_unique<tb::CalibratedClip>(tb::CalibrateClip(clip));
    return *calibrated;
  }
};

py::array_t<double> Frames(const std::vector<tb::SkeletonFrame>& frames) {
  py::array_t<double> a({py::ssize_t(frames.size()), py::ssize_t(tb::kNtuJointCount), py::ssize_t(3)});
  auto w = a.mutable_unchecked<3>();
  for (size_t f = 0; f < frames.size(); ++f)
    for (int j = 0; j < tb::kNtuJointCount; ++j)
      for (int k = 0; k < 3; ++k) w(py::ssize_t(f), j, k) = frames[f].joints[size_t(j)][k];
  return a;
}

std::vector<int> FrameIndices(const std::vector<tb::SkeletonFrame>& frames) {
  std::vector<int> out;
  for (const tb::SkeletonFrame& f : frames) out.push_back(f.frame);
  return out;
}

// A NAO arm pose from a dict joint -> rad (missing joints 0; an unknown name
// is refused as `teachme score --q` refuses it) or an array of the 10 joints.
Eigen::VectorXd NaoPose(const py::object& q) {
  if (py::isinstance<py::dict>(q)) {
    py::dict checked;
    for (const auto& [k, v] : py::reinterpret_borrow<py::dict>(q)) {
      if (!py::isinstance<py::str>(k)) tb::ThrowUserError("--q", "", "joint names must be strings");
      checked[k] = ToVector(py::make_tuple(v), "--q: " + k.cast<std::string>(), 1)[0];
    }
    return tb::ParseNaoArmPoseJson(PyToJson(checked), "--q");
  }
  std::string names;
  for (const char* n : tb::kNaoArmJointNames) names += (names.empty() ? "" : ", ") + std::string(n);
  return ToVector(q, "--q", tb::kNaoArmJointCount, names);
}

}  // namespace

void BindWorkflows(py::module_& m) {
  {
    py::dict scope;
    scope["__builtins__"] = py::module_::import("builtins");
    py::exec(R"(
class RunFailed(RuntimeError):
    """A workflow run that ended without finishing (the command line's exit 1):
    str(e) is the message `teachbench` prints ("run failed: WHY"), e.result the
    run's dict (what the command prints with --json)."""
    def __init__(self, message, result):
        super().__init__(message)
        self.result = result
    def __str__(self):
        return self.args[0]
RunFailed.__module__ = "teachbench"
)",
             scope);
    g_run_failed = scope["RunFailed"];
    g_run_failed.inc_ref();
    m.attr("RunFailed") = g_run_failed;
  }

  py::module_ bb = m.def_submodule("bed_bathing", "Workflow B (RL for Robotic Assisted Tasks, n.d.): the four wipe motions on the person in bed.");
  bb.def("run", &RunBedBathingPy, py::kw_only(), py::arg("tau") = 2.0, py::arg("arm") = py::none(),
         py::arg("physics") = "full", py::arg("zones") = py::none(), py::arg("out") = py::none(),
         py::arg("overwrite") = false, py::arg("scene") = py::none(), py::arg("session") = py::none(),
         py::arg("force_limit") = 10.0, py::arg("compliance") = true, py::arg("approach") = true,
         py::arg("demo") = py::none(), py::arg("pairs") = py::none(), py::arg("forcing") = "gaussian",
         py::arg("bases") = 4, py::arg("orientation") = "quaternion", py::arg("align_demo") = true,
         py::arg("skin_stiffness") = py::none(), py::arg("skin_damping") = py::none(), py::arg("progress") = py::none(),
         R"doc(
Runs the four wipe motions (`teachbench dmp run`) and returns the dict
`dmp run --json` prints: motions (per motion: time, path, forces in N,
speeds in m/s, wiped markers), arm, tau, physics, physics_steps, sim_time_s,
wall_time_s (the stepping alone, s), markers_wiped, markers_total and
max_force_between_motions_N.

tau: each DMP runs tau x its demonstrated duration; arm: "straight" |
"flexed" (None: the scene's); physics: "full" | "preview"; zones: an avoid
zones JSON; out: a folder to record the run into (refused when it exists
unless overwrite=True); force_limit in N; skin_stiffness (N/m) and
skin_damping (N s/m) override the scene's. The other keywords are the
command's options of the same names. The GIL is released; progress(fraction)
is called as it runs; Ctrl-C stops it (KeyboardInterrupt) and leaves no
recording. Raises teachbench.RunFailed when the run does not finish.)doc");

  m.def("replay", &ReplayPy, py::arg("scripts"), py::kw_only(), py::arg("out"), py::arg("jobs") = py::none(),
        py::arg("overwrite") = false, py::arg("progress") = py::none(), R"doc(
Runs replay scripts headless as `teachbench replay SCRIPT... --out OUT` does
(docs/replay.md): each run (script x sweep point) into OUT/<script>-<index>,
one in this process or several in `jobs` worker processes (default: the
cores) of the teachbench executable ($TB_TEACHBENCH_EXE, else the build's).
Returns the dict it writes to OUT/summary.json (per run: steps, sim_time_s,
wall_time_s, status, state_hash, the driver's results, ...). Run folders
that exist are refused unless overwrite=True. The GIL is released;
progress(fraction) over all runs; Ctrl-C stops the runs (workers are killed,
their unfinished folders removed, no summary.json) with KeyboardInterrupt.)doc");

  py::module_ tm = m.def_submodule("teachme", "Workflow A (TeachMe, n.d.): L_p2 of NAO poses against skeleton frames, pretraining, evaluation.");
  py::module_ sk = m.def_submodule("skeleton", "NTU RGB+D .skeleton clips: the main body's kept frames, calibrated into the NAO frame.");

  py::class_<PyClip> clip(sk, "Clip", R"doc(
An NTU RGB+D .skeleton clip as every teachbench tool reads it: the main body's
frames that the corrupted-frame filter keeps (TeachMe, n.d.), 25 joints each.
Made by teachbench.skeleton.read(path).)doc");
  clip.def_readonly("path", &PyClip::path, "The file it was read from.");
  clip.def_property_readonly("frames", [](const PyClip& c) { return Frames(c.clip.frames); },
                             "The kept frames' joints, float64 (F, 25, 3), Kinect camera space in m (NTU joint j at j - 1).");
  clip.def_property_readonly("frame_indices", [](const PyClip& c) { return FrameIndices(c.clip.frames); },
                             "The file frame index (0-based) of each kept frame.");
  clip.def("calibrated", [](PyClip& c) { return Frames(c.cal().frames); }, R"doc(
The kept frames calibrated into the NAO torso frame (origin at the torso, x
forward, y left, z up; m), float64 (F', 25, 3) — the rows `teachbench
skeleton calibrate` writes; degenerate frames are left out (F' <= F, see
calibrated_frame_indices()).)doc");
  clip.def("calibrated_frame_indices", [](PyClip& c) { return FrameIndices(c.cal().frames); },
           "The file frame index of each calibrated() frame.");
  clip.def("info", [](PyClip& c) { return JsonToPy(tb::SkeletonInfoJson(c.path, c.clip, c.cal())); },
           "The dict `teachbench skeleton info --json` prints: frames, valid_frames, dropped by reason, bodies, "
           "main_body_id, median_arm_bone_m, degenerate_calibration_frames.");
  clip.def_property_readonly("dropped", [](const PyClip& c) {
    py::list out;
    for (const auto& [f, reason] : c.clip.dropped) out.append(py::make_tuple(f, tb::DropReasonName(reason)));
    return out;
  }, "The frames the filter dropped: (file frame index, reason).");
  clip.def("__len__", [](const PyClip& c) { return c.clip.frames.size(); }, "The number of kept frames.");
  clip.def("__repr__", [](const PyClip& c) {
    return "<teachbench.skeleton.Clip '" + c.path + "' " + std::to_string(c.clip.frames.size()) + " of " +
           std::to_string(c.clip.info.frames) + " frames kept>";
  });
  sk.def("read", [](const py::object& path) {
    auto c = std::make_unique<PyClip>();
    c->path = PathString(path);
    py::gil_scoped_release release;
    c->clip = tb::LoadSkeletonClip(c->path);
    return c;
  }, py::arg("path"), "Reads an NTU .skeleton file (raises teachbench.Error naming the line of a broken one).");

  tm.def("score", [](const py::object& skeleton, int frame, const py::object& q) {
    const Eigen::VectorXd pose = NaoPose(q);
    tb::Lp2Result r;
    if (py::isinstance<PyClip>(skeleton)) {
      const PyClip& c = skeleton.cast<const PyClip&>();
      r = tb::RunTeachMeScore(c.clip, c.path, frame, pose);
    } else {
      r = tb::RunTeachMeScore(PathString(skeleton), frame, pose);
    }
    return JsonToPy(tb::TeachMeScoreJson(r));
  }, py::arg("skeleton"), py::arg("frame"), py::arg("q"), R"doc(
L_p2 (TeachMe, n.d.) of a NAO arm pose against a skeleton frame: the dict
`teachbench teachme score --json` prints (L_p2, delta_rad per arm segment in
rad, clamped_joints, degenerate_segments).

skeleton: a .skeleton path or a teachbench.skeleton.Clip; frame: the 0-based
frame index in the file (a kept one); q: a dict joint -> rad (missing
joints 0) or an array of the 10 NAO arm joints in kNaoArmJointNames order.)doc");
  tm.def("pretrain", [](const py::object& out, long frames, std::uint64_t seed, int eval_frames, bool overwrite,
                        const py::object& progress) {
    tb::TeachMePretrainCliOptions o;
    o.out = PathString(out);
    o.frames = frames;
    o.seed = seed;
    o.eval_frames = eval_frames;
    o.overwrite = overwrite;
    std::string text;
    RunLongCall(progress, [&](LongCallState& state) {
      text = tb::RunTeachMePretrain(o, [&state](const std::string&, double fraction, const std::string&) {
        state.checkpoint();
        state.report(fraction);
      });
    });
    return JsonToPy(text);
  }, py::arg("out"), py::kw_only(), py::arg("frames") = 500000, py::arg("seed") = 1, py::arg("eval_frames") = 1000,
         py::arg("overwrite") = false, py::arg("progress") = py::none(), R"doc(
Phases 1 and 2 on generated data (`teachbench teachme pretrain`): the skeleton
and NAO VAEs, then PPO on L_p2; writes the model folder `out` (atomically)
and returns the command's JSON as a dict. Loads libtorch on first use. The
GIL is released; progress(fraction) gets the current stage's fraction;
Ctrl-C stops it (KeyboardInterrupt) between epochs and updates, writing nothing.)doc");
  tm.def("evaluate", [](const py::object& models, const py::object& clips, int eval_frames, std::uint64_t seed,
                        const py::object& progress) {
    tb::TeachMeEvaluateCliOptions o;
    o.models = PathString(models);
    if (!clips.is_none())
      for (const py::handle& c : clips) o.clips.push_back(PathString(c));
    o.eval_frames = eval_frames;
    o.seed = seed;
    std::string text;
    RunLongCall(progress, [&](LongCallState& state) {
      text = tb::RunTeachMeEvaluate(o, [&state](const std::string&, double fraction, const std::string&) {
        state.checkpoint();
        state.report(fraction);
      });
    });
    return JsonToPy(text);
  }, py::arg("models"), py::kw_only(), py::arg("clips") = py::none(), py::arg("eval_frames") = 5000,
         py::arg("seed") = 1, py::arg("progress") = py::none(), R"doc(
`teachbench teachme evaluate --json` as a dict: average L_p2, L_p3 and the
teacher error (rad) on held-out generated frames, or L_p2 on the skeleton
files `clips`.)doc");
}

}  // namespace tbpy
