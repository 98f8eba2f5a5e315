#include "engine/workflows/ami/ami_cli.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_cli.h"
#include "engine/motion/dtw.h"
#include "engine/motion/fourier.h"
#include "engine/motion/sodtw.h"
#include "engine/workflows/ami/adaptation.h"
#include "engine/workflows/ami/arm_retarget.h"
#include "engine/workflows/ami/ddpg_estimator.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/joint_recording.h"
#include "engine/workflows/ami/people.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kAdaptResultVersion = 1;

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::string Join(const std::vector<std::string>& v, const char* sep = ", ") {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    std::string item = text.substr(start, comma - start);
    const size_t a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
    start = comma + 1;
  }
  return out;
}

DtwCost ParseCostOption(const std::string& text) {
  DtwCost c = DtwCost::kAbs;
  if (!ParseDtwCost(text, &c)) ThrowUserError("--cost", "", "expected abs or squared, got '" + text + "'");
  return c;
}

void EnsureDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowUserError(dir, "", "cannot create the folder: " + ec.message());
}

json FactorsJson(Factors f) { return json{{"alpha", f.alpha}, {"w", f.w}}; }

}  // namespace

Eigen::MatrixXd AmiDtwColumns(const std::string& path, const std::string& column) {
  const CsvTable t = ReadCsv(path);
  std::vector<int> cols;
  if (!column.empty()) {
    for (const std::string& name : SplitList(column)) {
      const int c = t.column(name);
      if (c < 0) ThrowUserError(path, "--column", "no column '" + name + "' (columns: " + Join(t.names) + ")");
      cols.push_back(c);
    }
    if (cols.empty()) ThrowUserError("--column", "", "empty column list");
  } else {
    for (size_t c = 0; c < t.names.size(); ++c)
      if (!(c == 0 && t.names[0] == "t")) cols.push_back(static_cast<int>(c));
    if (cols.size() != 1) {
      std::vector<std::string> names;
      for (int c : cols) names.push_back(t.names[static_cast<size_t>(c)]);
      ThrowUserError(path, "line 1",
                     std::to_string(cols.size()) + " data columns (" + Join(names) +
                         "); choose one (or several, comma-separated) with --column");
    }
  }
  if (t.data.rows() == 0) ThrowUserError(path, "", "no samples (only a header row)");
  Eigen::MatrixXd m(t.data.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) m.col(static_cast<Eigen::Index>(k)) = t.data.col(cols[k]);
  return m;
}

std::string RunAmiFit(const AmiFitCliOptions& o) { return RunAmiFit(o, LoadJointRecording(o.recording)); }

std::string RunAmiFit(const AmiFitCliOptions& o, const JointRecording& rec) {
  const int c = rec.resolveJoint(o.joint);
  const std::string joint = rec.joints[static_cast<size_t>(c)];
  FourierFitOptions fo;
  if (o.harmonics < 0) ThrowUserError("--harmonics", "", "must be >= 1 (or 0 to choose)");
  fo.harmonics = o.harmonics;
  fo.max_harmonics = std::max(8, o.harmonics);
  const FourierFit fit = FitFourier(rec.angles.col(c), fo, rec.source + ": column '" + joint + "'");
  if (!o.out.empty()) {
    FourierMotion m;
    m.sample_period_s = rec.sample_period_s;
    m.samples = rec.samples();
    m.joints.push_back({joint, fit.series});
    SaveFourierMotion(o.out, m);
  }
  if (o.json) {
    json j;
    j["w"] = fit.series.w;
    j["a0"] = fit.series.a0;
    j["a"] = Vec(fit.series.a);
    j["b"] = Vec(fit.series.b);
    j["harmonics"] = fit.series.harmonics();
    j["rms_residual"] = fit.rms_residual;
    j["joint"] = joint;
    j["cycles"] = fit.cycles;
    j["samples"] = rec.samples();
    if (!rec.notes.empty()) j["notes"] = rec.notes;
    return j.dump();
  }
  std::string s;
  for (const std::string& n : rec.notes) s += "note: " + n + "\n";
  s += joint + ": w " + Fmt("%.6f", fit.series.w) + " rad/sample (" + Fmt("%.1f", 2 * M_PI / fit.series.w) +
       " samples per cycle, " + Fmt("%.2f", fit.cycles) + " cycles), a0 " + Fmt("%.4f", fit.series.a0) + " rad, " +
       std::to_string(fit.series.harmonics()) + " harmonics, rms residual " + Fmt("%.4f", fit.rms_residual) + " rad";
  for (int k = 0; k < fit.series.harmonics(); ++k)
    s += "\n  k=" + std::to_string(k + 1) + ": a " + Fmt("%+.5f", fit.series.a[k]) + "  b " + Fmt("%+.5f", fit.series.b[k]);
  if (!o.out.empty()) s += "\nwrote " + o.out;
  return s;
}

std::string RunAmiDtw(const AmiDtwCliOptions& o) {
  ParseCostOption(o.cost);
  if (o.window < -1) ThrowUserError("--window", "", "must be >= 0 (samples)");
  const Eigen::MatrixXd a = AmiDtwColumns(o.a, o.column);  // a before b: the first bad file is the one named
  const Eigen::MatrixXd b = AmiDtwColumns(o.b, o.column);
  return RunAmiDtw(o, a, b);
}

std::string RunAmiDtw(const AmiDtwCliOptions& o, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  DtwOptions opt;
  opt.cost = ParseCostOption(o.cost);
  if (o.window < -1) ThrowUserError("--window", "", "must be >= 0 (samples)");
  opt.window = o.window;
  if (a.cols() != b.cols()) {
    ThrowUserError(o.b, "", std::to_string(b.cols()) + " columns against " + std::to_string(a.cols()) + " in " + o.a);
  }
  if (a.rows() == 0) ThrowUserError(o.a, "", "no samples (only a header row)");
  if (b.rows() == 0) ThrowUserError(o.b, "", "no samples (only a header row)");
  if (!a.allFinite()) ThrowUserError(o.a, "", "holds a value that is not a finite number");
  if (!b.allFinite()) ThrowUserError(o.b, "", "holds a value that is not a finite number");
  DtwWorkspace ws;
  // The path needs the whole matrix; past 50 M cells (400 MB) only the cost
  // is computed (two-diagonal memory) and path_length is null.
  const bool with_path = static_cast<double>(a.rows() + 1) * static_cast<double>(b.rows() + 1) <= 5e7;
  DtwResult r;
  if (with_path) {
    r = DtwWithPath(a, b, opt, ws);
  } else {
    r.cost = Dtw(a, b, opt, ws);
  }
  if (o.json) {
    json j{{"cost", r.cost}, {"local_cost", DtwCostName(opt.cost)}, {"samples", {a.rows(), b.rows()}}};
    j["path_length"] = with_path ? json(r.path_length) : json(nullptr);
    j["window"] = o.window < 0 ? json(nullptr) : json(o.window);
    return j.dump();
  }
  return "DTW (" + std::string(DtwCostName(opt.cost)) + ") " + Fmt("%.6g", r.cost) +
         (with_path ? " over a path of " + std::to_string(r.path_length) + " cells" : std::string(" (no path: too large)")) +
         " (" + std::to_string(a.rows()) + " x " + std::to_string(b.rows()) + " samples)";
}

namespace {
void CheckAdaptOptions(const AmiAdaptCliOptions& o) {
  if (o.mode != "adaptive" && o.mode != "instructor")
    ThrowUserError("--mode", "", "expected adaptive or instructor, got '" + o.mode + "'");
  ParseCostOption(o.cost);
  o.range.validate("--alpha-range/--w-range");
  if (!o.rule_path.empty() && o.mode != "instructor") ThrowUserError("--rule", "", "only with --mode instructor");
}
}  // namespace

std::string RunAmiAdapt(const AmiAdaptCliOptions& o) {
  CheckAdaptOptions(o);
  RegisterDdpgEstimator();
  MakeFactorEstimator(o.method, o.settings);  // an unknown method before the files
  if (!o.rule_path.empty()) LoadInstructorRule(o.rule_path);
  if (o.default_path.empty())
    ThrowUserError("--default", "", "required: the robot's default motion (CSV, Fourier JSON or .skeleton)");
  if (o.person_path.empty()) ThrowUserError("--person", "", "required: the person's recording (CSV or .skeleton)");
  // Skeleton clips become joint angles of the scene's robot.
  std::optional<RetargetRobot> robot;
  if (IsSkeletonPath(o.default_path) || IsSkeletonPath(o.person_path)) robot = LoadRetargetRobot(o.scene);
  ArmRetargetOptions ro;
  ro.side = o.person_arm;
  ro.trim_s = o.skeleton_trim_s;
  const DefaultMotion dm = LoadAmiDefaultMotion(o.default_path, robot ? &*robot : nullptr, ro);
  const JointRecording person = LoadAmiRecording(o.person_path, robot ? &*robot : nullptr, ro);
  // a skeleton's many joints: the scene's workflow joint unless --joint says
  const std::string joint = o.joint.empty() && robot && person.column(robot->joint) >= 0 ? robot->joint : o.joint;
  AmiAdaptCliOptions with_joint = o;
  with_joint.joint = joint;
  return RunAmiAdapt(with_joint, dm, person);
}

std::string RunAmiAdapt(const AmiAdaptCliOptions& o, const DefaultMotion& dm, const JointRecording& person) {
  CheckAdaptOptions(o);
  const DtwCost cost = ParseCostOption(o.cost);
  RegisterDdpgEstimator();
  std::unique_ptr<FactorEstimator> estimator = MakeFactorEstimator(o.method, o.settings);
  InstructorRule rule;
  if (!o.rule_path.empty()) rule = LoadInstructorRule(o.rule_path);
  const std::string& joint = o.joint;
  const AdaptationInput in = PrepareAdaptation(dm, person, joint, o.harmonics);
  const AdaptationResult r = Adapt(in, *estimator, o.range, cost, o.mode == "instructor" ? &rule : nullptr);
  const Factors adapted{r.estimate.alpha, r.estimate.w};

  json j;
  j["alpha"] = r.estimate.alpha;
  j["w"] = r.estimate.w;
  j["episodic_reward"] = r.estimate.episodic_reward;
  j["dtw_default"] = r.quality.dtw_default;
  j["dtw_adapted"] = r.quality.dtw_adapted;
  j["decrease_percent"] = r.quality.decrease_percent;
  if (!r.estimate.curve_reward.empty()) {
    j["curves"] = {{"episodic_reward", r.estimate.curve_reward},
                   {"alpha_ave", r.estimate.curve_alpha},
                   {"w_ave", r.estimate.curve_w}};
  }
  j["method"] = r.estimate.method;
  j["mode"] = o.mode;
  j["joint"] = in.joint;
  j["cost"] = DtwCostName(cost);
  j["cycle_samples"] = r.quality.cycle_samples;
  j["default"] = {{"alpha", 1.0}, {"w", in.default_series.w}, {"fit_rms_residual", in.default_fit_rms}};
  if (!in.notes.empty()) j["notes"] = in.notes;
  if (r.instructor) {
    const InstructorOutcome& io = *r.instructor;
    json a = json::array();
    for (const InstructorAssessment& s : io.assessments) {
      a.push_back({{"cycle", s.cycle},
                   {"start", s.start_sample},
                   {"played", FactorsJson(s.played)},
                   {"normalised_cost", s.normalised_cost},
                   {"decision", InstructorDecisionName(s.decision)},
                   {"level", s.level_after}});
    }
    json levels = json::array();
    for (const auto& [l, f] : io.levels) levels.push_back({{"level", l}, {"alpha", f.alpha}, {"w", f.w}});
    j["instructor"] = {{"start", FactorsJson(io.start)}, {"assessments", a},   {"level", io.level},
                       {"next", FactorsJson(io.next)},   {"levels", levels},  {"rule", json::parse(InstructorRuleToJson(io.rule))}};
  }
  if (!o.out_dir.empty()) {
    EnsureDir(o.out_dir);
    const std::string base = (fs::path(o.out_dir) / "").string();
    const FourierSeries s = AdaptedSeries(in.default_series, adapted);
    FourierMotion fm;
    fm.samples = static_cast<int>(in.default_samples.size());
    fm.joints.push_back({in.joint, s});
    SaveFourierMotion(base + "adapted.json", fm);
    JointRecording rec;
    rec.joints = {in.joint};
    rec.angles = SampleFourier(s, fm.samples);
    SaveJointRecording(base + "adapted.csv", rec);
    json file = j;
    file["format"] = "teachbench-ami-adapt";
    file["version"] = kAdaptResultVersion;
    file["default_file"] = o.default_path;
    file["person_file"] = o.person_path;
    WriteFileAtomic(base + "result.json", file.dump(1) + "\n");
    j["out"] = o.out_dir;
  }
  if (o.json) return j.dump();
  std::string s;
  for (const std::string& n : in.notes) s += "note: " + n + "\n";
  s += in.joint + " (" + r.estimate.method + ", " + o.mode + "): alpha " + Fmt("%.4f", r.estimate.alpha) + ", w " +
       Fmt("%.5f", r.estimate.w) + " rad/sample (default 1, " + Fmt("%.5f", in.default_series.w) +
       "), episodic reward " + Fmt("%.3f", r.estimate.episodic_reward) + "\n";
  s += "DTW (" + std::string(DtwCostName(cost)) + ") over one default cycle (" + std::to_string(r.quality.cycle_samples) +
       " samples): default " + Fmt("%.4f", r.quality.dtw_default) + ", adapted " + Fmt("%.4f", r.quality.dtw_adapted) +
       ", decrease " + Fmt("%.1f", r.quality.decrease_percent) + " %";
  if (r.instructor) {
    for (const InstructorAssessment& a : r.instructor->assessments) {
      s += "\ncycle " + std::to_string(a.cycle + 1) + ": played alpha " + Fmt("%.3f", a.played.alpha) + ", w " +
           Fmt("%.4f", a.played.w) + ", normalised cost " + Fmt("%.4f", a.normalised_cost) + " -> " +
           InstructorDecisionName(a.decision) + " (level " + Fmt("%.2f", a.level_after) + ")";
    }
    s += "\nnext: alpha " + Fmt("%.3f", r.instructor->next.alpha) + ", w " + Fmt("%.4f", r.instructor->next.w);
  }
  if (!o.out_dir.empty()) s += "\nwrote " + o.out_dir + "/{adapted.csv, adapted.json, result.json}";
  return s;
}

std::string RunAmiReplayCli(const AmiReplayCliOptions& o) {
  const AmiReplayRunResult r = RunAmiReplay(o);
  if (!r.status.ok()) ThrowUserError("ami replay", "", r.status.text());
  json j = json::parse(r.summary_json);
  if (!r.dir.empty()) j["out"] = r.dir;
  j["sim_time_s"] = r.sim_time_s;
  if (o.json) return j.dump();
  std::string s = j["joint"].get<std::string>() + " on " + j["robot_joint"].get<std::string>() + " (" +
                  j["method"].get<std::string>() + "): " + std::to_string(j["episodes"].get<int>()) + " episodes in " +
                  Fmt("%.1f", r.sim_time_s) + " s, R_m " + Fmt("%.2f", o.r_m) + " -> " + Fmt("%.2f", j["r_m"].get<double>());
  for (const json& w : j["switches"])
    s += "\n  t " + Fmt("%6.2f", w["t"].get<double>()) + " s  episode " + std::to_string(w["episode"].get<int>()) +
         ": reward " + Fmt("%.3f", w["reward"].get<double>()) + " -> alpha " + Fmt("%.4f", w["alpha"].get<double>()) +
         ", w " + Fmt("%.5f", w["w"].get<double>());
  if (j["switches"].empty()) s += "\n  no episode beat R_m: the robot kept the default motion";
  s += "\nrms tracking error " + Fmt("%.5f", j["rms_tracking_error_rad"].get<double>()) + " rad";
  if (!r.dir.empty()) s += "\nrecorded in " + r.dir;
  return s;
}

std::string RunAmiGenerate(const AmiGenerateCliOptions& o) {
  if (o.out_dir.empty()) ThrowUserError("--out", "", "required: the folder to write the subjects into");
  const std::vector<std::string> files = WriteGeneratedSubjects(o.out_dir, o.seed);
  return "wrote " + std::to_string(files.size()) + " files into " + o.out_dir + " (seed " + std::to_string(o.seed) + ")";
}

std::string RunAmiTable(const AmiTableCliOptions& o) {
  if (o.group != "slow" && o.group != "fast" && o.group != "weighted")
    ThrowUserError("--group", "", "expected slow, fast or weighted, got '" + o.group + "'");
  const DtwCost cost = ParseCostOption(o.cost);
  o.range.validate("--alpha-range/--w-range");
  RegisterDdpgEstimator();
  std::unique_ptr<FactorEstimator> estimator = MakeFactorEstimator(o.method, o.settings);
  const std::string manifest_path = (fs::path(o.dir) / "subjects.json").string();
  const SubjectManifest man = LoadSubjectManifest(manifest_path);
  const DefaultMotion dm = LoadDefaultMotion((fs::path(o.dir) / man.default_file).string());
  json rows = json::array();
  double sum = 0.0, paper_sum = 0.0;
  int count = 0, paper_count = 0;
  std::string text;
  int cycle = 0;
  for (size_t k = 0; k < man.subjects.size(); ++k) {
    const SubjectSpec& spec = man.subjects[k];
    if (spec.group != o.group) continue;
    const JointRecording person = LoadJointRecording((fs::path(o.dir) / man.files[k]).string());
    const AdaptationInput in = PrepareAdaptation(dm, person, kHammerJoint);
    const AdaptationResult r = Adapt(in, *estimator, o.range, cost);
    cycle = r.quality.cycle_samples;
    json row{{"subject", spec.id},
             {"number", spec.number},
             {"generator", {{"alpha", spec.alpha}, {"w", spec.w}, {"alpha_end", spec.alpha_end}, {"w_end", spec.w_end}}},
             {"alpha", r.estimate.alpha},
             {"w", r.estimate.w},
             {"episodic_reward", r.estimate.episodic_reward},
             {"dtw_default", r.quality.dtw_default},
             {"dtw_adapted", r.quality.dtw_adapted},
             {"decrease_percent", r.quality.decrease_percent}};
    row["paper_decrease_percent"] = std::isfinite(spec.paper_decrease_percent) ? json(spec.paper_decrease_percent) : json(nullptr);
    if (!spec.paper_note.empty()) row["paper_note"] = spec.paper_note;
    rows.push_back(row);
    sum += r.quality.decrease_percent;
    ++count;
    if (std::isfinite(spec.paper_decrease_percent)) {
      paper_sum += spec.paper_decrease_percent;
      ++paper_count;
    }
    char line[256];
    const std::string gen = o.group == "weighted" ? Fmt("%.2f", spec.alpha) + "->" + Fmt("%.2f", spec.alpha_end) + " / " +
                                                        Fmt("%.3f", spec.w) + "->" + Fmt("%.3f", spec.w_end)
                                                  : Fmt("%.3f", spec.alpha) + " / " + Fmt("%.4f", spec.w);
    std::snprintf(line, sizeof line, "%-12s %-24s %6.3f / %.4f  %10.3f %11.3f %10.1f %8s\n", spec.id.c_str(),
                  gen.c_str(), r.estimate.alpha, r.estimate.w, r.quality.dtw_default, r.quality.dtw_adapted,
                  r.quality.decrease_percent,
                  std::isfinite(spec.paper_decrease_percent) ? Fmt("%.1f", spec.paper_decrease_percent).c_str() : "-");
    text += line;
  }
  if (count == 0) ThrowUserError(manifest_path, "subjects", "no subject in group '" + o.group + "'");
  // The paper's text gives group means of 78 % (slow; its Table 3 averages 73.6) and 68 % (fast).
  const json paper_text = o.group == "slow" ? json(78.0) : o.group == "fast" ? json(68.0) : json(nullptr);
  json j{{"group", o.group},
         {"method", estimator->name()},
         {"cost", DtwCostName(cost)},
         {"cycle_samples", cycle},
         {"subjects", rows},
         {"mean_decrease_percent", sum / count}};
  j["paper_mean_decrease_percent"] = paper_count ? json(paper_sum / paper_count) : json(nullptr);
  j["paper_text_mean_decrease_percent"] = paper_text;
  if (o.json) return j.dump();
  const char* table = o.group == "slow" ? "Taghavi et al., n.d., Table 3" : o.group == "fast" ? "Taghavi et al., n.d., Table 4" : "Taghavi et al., n.d., Fig. 8 (no numbers published)";
  std::string s = o.group + " subjects (" + table + "), method " + estimator->name() + ", DTW " + DtwCostName(cost) +
                  " over one default cycle (" + std::to_string(cycle) + " samples)\n";
  char head[256];
  std::snprintf(head, sizeof head, "%-12s %-24s %-16s %10s %11s %10s %8s\n", "subject", "generator alpha / w",
                "ours alpha / w", "DTW default", "DTW adapted", "decrease %", "paper %");
  s += head + text;
  s += "mean decrease " + Fmt("%.1f", sum / count) + " %";
  if (paper_count) s += "; paper: table " + Fmt("%.1f", paper_sum / paper_count) + " %, text " + Fmt("%.0f", paper_text.get<double>()) + " %";
  return s;
}

std::string RunAmiSodtw(const AmiSodtwCliOptions& o) {
  const DtwCost cost = ParseCostOption(o.cost);
  if (!(o.threshold >= 0.0 && o.threshold < 1.0)) ThrowUserError("--threshold", "", "must be in [0, 1)");
  const JointRecording ref = LoadJointRecording(o.reference), person = LoadJointRecording(o.person);
  std::vector<std::string> joints;
  if (!o.joints.empty()) {
    joints = SplitList(o.joints);
    for (const std::string& n : joints) {
      if (ref.column(n) < 0) ThrowUserError(o.reference, "--joints", "no column '" + n + "' (columns: " + Join(ref.joints) + ")");
      if (person.column(n) < 0) ThrowUserError(o.person, "--joints", "no column '" + n + "' (columns: " + Join(person.joints) + ")");
    }
    if (joints.empty()) ThrowUserError("--joints", "", "empty joint list");
  } else {
    for (const std::string& n : ref.joints)
      if (person.column(n) >= 0) joints.push_back(n);
    if (joints.empty()) ThrowUserError(o.person, "line 1", "no joint column in common with " + o.reference);
  }
  const Eigen::Index J = static_cast<Eigen::Index>(joints.size());
  Eigen::MatrixXd R(ref.samples(), J), P(person.samples(), J);
  for (Eigen::Index x = 0; x < J; ++x) {
    R.col(x) = ref.angles.col(ref.column(joints[static_cast<size_t>(x)]));
    P.col(x) = person.angles.col(person.column(joints[static_cast<size_t>(x)]));
  }
  Eigen::VectorXd kappa;
  if (o.weights == "range") {
    kappa = RangeWeights(R, o.threshold);
  } else {
    kappa = ParseVectorOption(o.weights, static_cast<int>(J), "--weights", Join(joints, ","));
    for (Eigen::Index x = 0; x < J; ++x)
      if (kappa[x] < 0.0) ThrowUserError("--weights", "value " + std::to_string(x + 1), "must be >= 0");
    if (!(kappa.sum() > 0.0)) ThrowUserError("--weights", "", "at least one weight must be > 0");
  }
  Eigen::Index dominant = 0;
  kappa.maxCoeff(&dominant);
  const std::string dj = joints[static_cast<size_t>(dominant)];
  const FourierFit rf = FitFourier(R.col(dominant), {}, o.reference + ": column '" + dj + "'");
  const FourierFit pf = FitFourier(P.col(dominant), {}, o.person + ": column '" + dj + "'");
  const int M = rf.series.cycleSamples();
  if (R.rows() < M)
    ThrowUserError(o.reference, "", std::to_string(R.rows()) + " samples are shorter than one cycle (" + std::to_string(M) + ")");
  SodtwOptions so;
  so.cost = cost;
  SodtwTracker t(R.topRows(M), kappa, rf.series.fundamentalPhase(), so);
  t.setPersonPhase(pf.series.w, pf.series.fundamentalPhase());
  json segs = json::array();
  auto segJson = [&](const SodtwSegment& s, bool closed) {
    json jc;
    for (Eigen::Index x = 0; x < J; ++x)
      jc[joints[static_cast<size_t>(x)]] = closed ? t.lastClosedJointCost(static_cast<int>(x)) : t.openJointCost(static_cast<int>(x));
    return json{{"start", s.start}, {"length", s.length}, {"cost", s.cost}, {"complete", s.complete}, {"joint_costs", jc}};
  };
  double sum = 0.0;
  int complete = 0;
  for (Eigen::Index j = 0; j < P.rows(); ++j) {
    const Eigen::VectorXd y = P.row(j).transpose();
    if (t.push(y)) {
      segs.push_back(segJson(t.lastClosed(), true));
      sum += t.lastClosed().cost;
      ++complete;
    }
  }
  const SodtwSegment last = t.open();
  segs.push_back(segJson(last, false));
  const double overall = complete ? sum / complete : last.cost;
  json w;
  for (Eigen::Index x = 0; x < J; ++x) w[joints[static_cast<size_t>(x)]] = kappa[x];
  json j{{"segments", segs},          {"cost", overall},        {"weights", w},
         {"complete_segments", complete}, {"reference_samples", M}, {"reference_w", rf.series.w},
         {"person_w", pf.series.w},   {"phase_joint", dj},      {"local_cost", DtwCostName(cost)}};
  if (o.json) return j.dump();
  std::string s = "SODTW (" + std::string(DtwCostName(cost)) + ") against a " + std::to_string(M) +
                  "-sample reference cycle; weights";
  for (Eigen::Index x = 0; x < J; ++x) s += " " + joints[static_cast<size_t>(x)] + " " + Fmt("%.3f", kappa[x]);
  s += "; phase from " + dj + " (person w " + Fmt("%.4f", pf.series.w) + " rad/sample)\n";
  for (const json& g : segs)
    s += "segment at " + std::to_string(g["start"].get<int>()) + " (" + std::to_string(g["length"].get<int>()) +
         " samples" + (g["complete"].get<bool>() ? "" : ", open") + "): cost " + Fmt("%.4f", g["cost"].get<double>()) + "\n";
  s += "cost " + Fmt("%.4f", overall) + " (mean of " + std::to_string(complete) + " complete segments)";
  return s;
}

std::string RunAmiFuzzy(const AmiFuzzyCliOptions& o) {
  if (!std::isfinite(o.cost) || o.cost < 0.0) ThrowUserError("--cost", "", "must be a finite number >= 0");
  if (!std::isfinite(o.range) || o.range < 0.0) ThrowUserError("--range", "", "must be a finite number >= 0");
  const FuzzyEngine e = FuzzyEngine::Load(o.rules);
  const int ci = e.input("cost"), ri = e.input("range"), ai = e.output("amplitude"), fi = e.output("frequency");
  if (ci < 0 || ri < 0) ThrowUserError(o.rules, "inputs", "ami fuzzy needs inputs named cost and range");
  if (ai < 0 || fi < 0) ThrowUserError(o.rules, "outputs", "ami fuzzy needs outputs named amplitude and frequency");
  if (e.inputs().size() != 2) ThrowUserError(o.rules, "inputs", "ami fuzzy feeds only cost and range");
  std::vector<double> in(2);
  in[static_cast<size_t>(ci)] = o.cost;
  in[static_cast<size_t>(ri)] = o.range;
  const std::vector<double> out = e.infer(in);
  json firing = json::array();
  for (size_t r = 0; r < e.rules().size(); ++r)
    if (e.firing()[r] > 0.0) firing.push_back({{"rule", e.rules()[r].text}, {"strength", e.firing()[r]}});
  const double ratio = o.cost / e.inputs()[static_cast<size_t>(ci)].scale;
  if (o.json) {
    json j{{"amplitude", out[static_cast<size_t>(ai)]}, {"frequency", out[static_cast<size_t>(fi)]},
           {"cost_relative", ratio}, {"firing", firing}};
    for (size_t k = 0; k < out.size(); ++k)
      if (static_cast<int>(k) != ai && static_cast<int>(k) != fi) j[e.outputs()[k].name] = out[k];
    return j.dump();
  }
  std::string s = "cost " + Fmt("%.4g", o.cost) + " (" + Fmt("%.3f", ratio) + " of the class average), range " +
                  Fmt("%.3f", o.range) + ": amplitude x" + Fmt("%.3f", out[static_cast<size_t>(ai)]) + ", frequency x" +
                  Fmt("%.3f", out[static_cast<size_t>(fi)]);
  for (const json& f : firing) s += "\n  " + Fmt("%.3f", f["strength"].get<double>()) + "  " + f["rule"].get<std::string>();
  return s;
}

}  // namespace tb
