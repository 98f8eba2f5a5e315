// `teachbench ami gru train|generate|table` and `ami costs`: Multi-Joint AMI's GRU
// reference generator and Table II on the generated fist-bump subjects.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_cli.h"
#include "engine/workflows/ami/ami_cli.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/gru_generator.h"
#include "engine/workflows/ami/joint_recording.h"
#include "engine/workflows/ami/multijoint.h"
#include "engine/workflows/ami/people.h"

namespace tb {

namespace {

using nlohmann::json;

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void CheckModelStem(const std::string& stem, const char* option) {
  if (stem.empty()) ThrowUserError(option, "", "required: the model's path without extension (MODEL.pt, MODEL.json, MODEL.generator.json)");
}

}  // namespace

std::string RunAmiGruTrain(const AmiGruTrainCliOptions& o, const std::function<void(int, int, double)>& progress) {
  CheckModelStem(o.out, "--out");
  if (o.epochs < 1 || o.epochs > 1000000) ThrowUserError("--epochs", "", "must be a whole number from 1 to 1000000");
  if (o.batch < 1 || o.batch > 100000) ThrowUserError("--batch", "", "must be a whole number from 1 to 100000");
  if (o.hidden < 1 || o.hidden > 4096) ThrowUserError("--hidden", "", "must be a whole number from 1 to 4096");
  if (!(o.lr > 0) || !(o.lr < 1)) ThrowUserError("--lr", "", "must be in (0, 1)");
  if (o.lr_schedule != "constant" && o.lr_schedule != "cosine" && o.lr_schedule != "step")
    ThrowUserError("--lr-schedule", "", "expected constant, cosine or step, got '" + o.lr_schedule + "'");
  if (!(o.input_noise >= 0.0 && o.input_noise <= 10.0))
    ThrowUserError("--input-noise", "", "must be from 0 to 10 (standard deviations of the standardised inputs)");
  const std::vector<int> subjects = ParseSubjectList(o.subjects, "--subjects");
  const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
  if (!parent.empty() && !IsFolder(parent))
    ThrowUserError("--out", "", "folder '" + parent.string() + "' does not exist");
  const AmiGruDataset data = FistBumpTrainingSet(subjects);
  AmiGruTrainOptions to;
  to.epochs = o.epochs;
  to.batch = o.batch;
  to.lr = o.lr;
  to.lr_schedule = o.lr_schedule;
  to.input_noise = o.input_noise;
  to.seed = o.seed;
  to.gru_hidden = o.hidden;
  to.dense_hidden = o.hidden;
  AmiGruGenerator g = TrainAmiGru(data, to, [&](int e, double loss) {
    if (progress) progress(e, o.epochs, loss);
  });
  g.training_subjects = subjects;
  g.save(o.out);
  json j{{"model", o.out},
         {"epochs", o.epochs},
         {"sequences", data.size()},
         {"final_loss", g.training_loss.back()},
         {"loss", g.training_loss},
         {"subjects", subjects}};
  if (o.json) return j.dump();
  return "trained " + std::to_string(o.epochs) + " epochs on " + std::to_string(data.size()) +
         " sequences; loss " + Fmt("%.4f", g.training_loss.front()) + " -> " + Fmt("%.4f", g.training_loss.back()) +
         "; wrote " + o.out + ".pt, .json, .generator.json";
}

std::string RunAmiGruGenerate(const AmiGruGenerateCliOptions& o) {
  CheckModelStem(o.model, "--model");
  if (o.inputs.empty()) ThrowUserError("--inputs", "", "required: a recording CSV or the comma-separated input vector");
  if (o.out.empty()) ThrowUserError("--out", "", "required: the reference CSV to write");
  if (!(o.amplitude > 0) || o.amplitude > 10) ThrowUserError("--amplitude", "", "must be in (0, 10]");
  if (!(o.frequency > 0) || o.frequency > 10) ThrowUserError("--frequency", "", "must be in (0, 10]");
  if (o.samples < 1 || o.samples > 100000) ThrowUserError("--samples", "", "must be a whole number from 1 to 100000");
  const AmiGruGenerator g = AmiGruGenerator::Load(o.model);
  const int J = static_cast<int>(g.joints().size());
  Eigen::VectorXd f;
  if (IsFile(o.inputs)) {
    const JointRecording rec = LoadJointRecording(o.inputs);
    Eigen::MatrixXd m(rec.samples(), J);
    for (int j = 0; j < J; ++j) {
      const int c = rec.column(g.joints()[static_cast<size_t>(j)]);
      if (c < 0) ThrowUserError(o.inputs, "line 1", "no column '" + g.joints()[static_cast<size_t>(j)] + "' (the model's joints)");
      m.col(j) = rec.angles.col(c);
    }
    f = g.features(m, o.inputs);
  } else {
    f = ParseVectorOption(o.inputs, GruFeatureCount(J), "--inputs",
                          "2 amplitudes per joint, w, a range per joint (or a recording CSV that exists)");
  }
  f = ApplyFactorsToFeatures(f, J, o.amplitude, o.frequency);
  JointRecording out;
  out.joints = g.joints();
  out.angles = g.generate(f, o.samples);
  SaveJointRecording(o.out, out);
  json j{{"out", o.out}, {"inputs", std::vector<double>(f.data(), f.data() + f.size())}, {"samples", o.samples},
         {"joints", g.joints()}};
  if (o.json) return j.dump();
  return "wrote " + std::to_string(o.samples) + " samples of " + std::to_string(J) + " joints to " + o.out;
}

std::string RunAmiGruTable(const AmiGruTableCliOptions& o) {
  CheckModelStem(o.model, "--model");
  const std::vector<int> subjects = ParseSubjectList(o.subjects, "--subjects");
  const AmiGruGenerator g = AmiGruGenerator::Load(o.model);
  if (g.joints().size() != 4) ThrowUserError(o.model + ".generator.json", "joints", "the fist-bump table needs the 4 Zeno arm joints");
  const AmiGruTable t = AmiGruTableThree(g, subjects);
  json rows = json::array();
  for (const AmiGruTableRow& r : t.rows)
    rows.push_back({{"variation", r.variation},
                    {"amplitude", r.amplitude},
                    {"frequency", r.frequency},
                    {"rmse", {r.rmse_first, r.rmse_second}},
                    {"paper", {r.paper_first, r.paper_second}}});
  json j{{"rows", rows}, {"joints", {t.first_joint, t.second_joint}}, {"subjects", subjects}, {"unit", "rad"}};
  if (o.json) return j.dump();
  std::string s = "Multi-Joint AMI, n.d., Table III: RMSE (rad) per variation, ours (" + t.first_joint + ", " + t.second_joint +
                  ") beside the paper's (first, second joint)\n";
  for (const AmiGruTableRow& r : t.rows) {
    char line[160];
    std::snprintf(line, sizeof line, "%-20s %.3f %.3f   paper %.2f %.2f\n", r.variation.c_str(), r.rmse_first,
                  r.rmse_second, r.paper_first, r.paper_second);
    s += line;
  }
  s.pop_back();
  return s;
}

std::string RunAmiCosts(const AmiCostsCliOptions& o) {
  const std::vector<FistBumpModeCost> t = FistBumpTableTwo(o.seed);
  const Eigen::VectorXd k = FistBumpWeights();
  json modes = json::array();
  for (const FistBumpModeCost& c : t)
    modes.push_back({{"mode", FistBumpSpeedName(c.speed)}, {"mean", c.mean}, {"std", c.std}, {"paper_mean", c.paper_mean},
                     {"paper_std", c.paper_std}, {"subjects", c.costs}});
  json w;
  const char* names[4] = {"shoulder_alpha", "shoulder_beta", "elbow_theta", "elbow_gamma"};
  for (int j = 0; j < 4; ++j) w[names[j]] = k[j];
  json j{{"modes", modes}, {"weights", w}, {"seed", o.seed}};
  if (o.json) return j.dump();
  std::string s = "Multi-Joint AMI, n.d., Table II on the generated fist-bump subjects (multi-joint SODTW, mean over each subject's cycles)\n";
  for (const FistBumpModeCost& c : t) {
    char line[160];
    std::snprintf(line, sizeof line, "%-7s %.3f +- %.3f   paper %.2f +- %.2f\n", FistBumpSpeedName(c.speed), c.mean,
                  c.std, c.paper_mean, c.paper_std);
    s += line;
  }
  s.pop_back();
  return s;
}

}  // namespace tb

namespace tb {

std::string RunAmiMultiJointCli(const AmiMultiJointCliOptions& o) {
  const AmiMultiJointRunResult r = RunAmiMultiJoint(o);
  if (!r.status.ok()) ThrowUserError("ami multijoint", "", "the run stopped: " + r.status.text());
  if (o.json) return r.summary_json;
  const json s = json::parse(r.summary_json);
  std::string text = "multi-joint AMI: " + std::to_string(s["segments"].size()) + " person cycles, " +
                     std::to_string(s["references"].get<int>()) + " references; final amplitude x" +
                     Fmt("%.3f", s["final"]["amplitude"].get<double>()) + ", frequency x" +
                     Fmt("%.3f", s["final"]["frequency"].get<double>());
  for (const json& g : s["segments"])
    text += "\n  cycle at " + std::to_string(g["start"].get<int>()) + ": cost " + Fmt("%.3f", g["cost"].get<double>()) +
            " -> amplitude x" + Fmt("%.3f", g["amplitude"].get<double>()) + ", frequency x" +
            Fmt("%.3f", g["frequency"].get<double>());
  if (!r.dir.empty()) text += "\nrecording: " + r.dir;
  return text;
}

std::string RunAmiFistBump(const AmiFistBumpCliOptions& o) {
  namespace fs = std::filesystem;
  if (o.out_dir.empty()) ThrowUserError("--out", "", "required: the folder to write into");
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) ThrowUserError(o.out_dir, "", "cannot create the folder: " + ec.message());
  const std::string base = (fs::path(o.out_dir) / "").string();
  json files = json::array();
  for (int m = 0; m < 3; ++m) {
    const FistBumpSpeed sp = static_cast<FistBumpSpeed>(m);
    JointRecording ref;
    ref.joints = kZenoArmJoints;
    ref.angles = FistBumpReference(sp).sample();
    const std::string rf = std::string("reference_") + FistBumpSpeedName(sp) + ".csv";
    SaveJointRecording(base + rf, ref);
    files.push_back({{"file", rf}, {"speed", FistBumpSpeedName(sp)}, {"subject", 0}});
    for (const FistBumpSubject& s : FistBumpSubjects(o.seed)) {
      char name[64];
      std::snprintf(name, sizeof name, "subject_%02d_%s.csv", s.number, FistBumpSpeedName(sp));
      SaveJointRecording(base + name, GenerateFistBump(s, sp));
      files.push_back({{"file", name}, {"speed", FistBumpSpeedName(sp)}, {"subject", s.number}, {"train", s.train}});
    }
  }
  json j{{"format", "teachbench-ami-fist-bump"}, {"version", 1}, {"seed", o.seed},
         {"command", "teachbench ami fist-bump --out DIR --seed " + std::to_string(o.seed)}, {"files", files}};
  WriteFileAtomic(base + "fist_bump.json", j.dump(1) + "\n");
  return "wrote " + std::to_string(files.size()) + " recordings and fist_bump.json to " + o.out_dir;
}

}  // namespace tb
