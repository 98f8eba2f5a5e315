#include "engine/workflows/teachme/teachme_cli.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/teachme/evaluation.h"
#include "engine/workflows/teachme/taught_frames.h"
#include "engine/core/atomic_file.h"

namespace tb {

Lp2Result RunTeachMeScore(const std::string& skeleton_path, int frame, const Eigen::VectorXd& q) {
  return RunTeachMeScore(LoadSkeletonClip(skeleton_path), skeleton_path, frame, q);
}

Lp2Result RunTeachMeScore(const SkeletonClip& clip, const std::string& skeleton_path, int frame,
                          const Eigen::VectorXd& q) {
  if (q.size() != kNaoArmJointCount || !q.allFinite())
    ThrowUserError("--q", "", "expected " + std::to_string(kNaoArmJointCount) + " finite joint values (rad)");
  const std::string place = "frame " + std::to_string(frame);
  if (frame < 0 || frame >= clip.info.frames)
    ThrowUserError(skeleton_path, place, "no such frame: the file has " + std::to_string(clip.info.frames) +
                                             " frames (0-based --frame)");
  const SkeletonFrame* kept = nullptr;
  for (const SkeletonFrame& f : clip.frames)
    if (f.frame == frame) kept = &f;
  if (!kept) {
    for (const auto& [f, reason] : clip.dropped)
      if (f == frame)
        ThrowUserError(skeleton_path, place,
                       std::string("dropped by the filter (") + DropReasonName(reason) + "); pick a kept frame");
    ThrowUserError(skeleton_path, place, "not a kept frame");
  }
  SkeletonJoints calibrated;
  CalibrationStatus status = CalibrateSkeleton(kept->joints, calibrated);
  if (status != CalibrationStatus::kOk)
    ThrowUserError(skeleton_path, place, std::string("cannot calibrate this frame: ") + CalibrationStatusName(status));
  RobotModel nao = LoadUrdf(NaoUrdfPath());
  Lp2Reward reward(nao);
  return reward.evaluate(calibrated, q);
}

std::string TeachMeScoreJson(const Lp2Result& r) {
  nlohmann::json j;
  j["L_p2"] = r.L_p2;
  j["delta_rad"] = nlohmann::json::object();
  for (int s = 0; s < kArmSegmentCount; ++s) j["delta_rad"][kArmSegmentNames[size_t(s)]] = r.delta_rad[size_t(s)];
  j["clamped_joints"] = nlohmann::json::array();
  for (int i = 0; i < kNaoArmJointCount; ++i)
    if (r.clamped_joints & (1u << i)) j["clamped_joints"].push_back(kNaoArmJointNames[size_t(i)]);
  j["degenerate_segments"] = nlohmann::json::array();
  for (int s = 0; s < kArmSegmentCount; ++s)
    if (r.degenerate_segments & (1u << s)) j["degenerate_segments"].push_back(kArmSegmentNames[size_t(s)]);
  return j.dump(2);
}

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void RefuseExisting(const std::string& path, bool overwrite, const char* option) {
  if (path.empty()) ThrowUserError(option, "", "missing: name the output folder");
  if (!overwrite && Exists(path)) ThrowUserError(path, "", "already exists; pass --overwrite to replace it");
}

void Report(const TeachMeProgress& p, const std::string& stage, double fraction, const std::string& line = {}) {
  if (p) p(stage, fraction, line);
}

std::string RowLine(const TeachUpdateRow& r) {
  char buf[256];
  if (r.eval.has_teacher)
    std::snprintf(buf, sizeof buf,
                  "taught %5ld  L_p2 %.4f  L_p3 %.4f  teacher error %.4f rad  wrist yaw error %.4f rad", r.taught,
                  r.eval.all.L_p2, r.eval.all.L_p3, r.eval.all.teacher_error_rad, r.eval.all.wrist_yaw_error_rad);
  else
    std::snprintf(buf, sizeof buf, "taught %5ld  update L_p3 %.4f -> %.4f on its batch", r.taught,
                  r.stats.mean_L_p3_before, r.stats.mean_L_p3_after);
  return buf;
}

}  // namespace

std::string RunTeachMePretrain(const TeachMePretrainCliOptions& o, const TeachMeProgress& progress) {
  RefuseExisting(o.out, o.overwrite, "--out");
  const fs::path parent = fs::absolute(o.out).parent_path();
  if (!IsFolder(parent)) ThrowUserError(o.out, "", "the parent folder does not exist");
  if (o.eval_frames < 0 || o.eval_frames > 100000) ThrowUserError("--eval-frames", "", "must be 0..100000 per class");
  const auto start = std::chrono::steady_clock::now();
  const PretrainOptions po = PretrainOptionsForFrames(o.frames, o.seed);
  const RobotModel nao = LoadUrdf(NaoUrdfPath());
  TeachMeModels models = Pretrain(nao, po, [&](const PretrainEvent& e) { Report(progress, e.stage, e.fraction, e.line); });
  if (o.eval_frames > 0) {
    Report(progress, "evaluate", 0.0);
    const SkeletonFrameSet set = MakeEvaluationSet(nao, o.eval_frames, o.seed);
    Lp2Reward reward(nao);
    const TeachMeEvaluation e = EvaluatePoses(set, models.predict(set.features), reward);
    models.manifest.metrics_json = TeachMeEvaluationToJson(e);
    char line[256];
    std::snprintf(line, sizeof line,
                  "held-out evaluation (%d frames): L_p2 %.4f  L_p3 %.4f  teacher error %.4f rad  wrist yaw error %.4f rad",
                  e.all.frames, e.all.L_p2, e.all.L_p3, e.all.teacher_error_rad, e.all.wrist_yaw_error_rad);
    Report(progress, "evaluate", 1.0, line);
  }
  Report(progress, "save", 0.0);
  SaveTeachMeModels(models, o.out, o.overwrite);
  Report(progress, "save", 1.0, "wrote " + o.out);
  json j;
  j["models"] = o.out;
  j["frames"] = o.frames;
  j["seed"] = o.seed;
  j["seconds"] = Seconds(start);
  j["phase1"] = json::parse(models.manifest.phase1_json);
  j["phase2"] = json::parse(models.manifest.phase2_json);
  j["evaluation"] = models.manifest.metrics_json.empty() ? json(nullptr) : json::parse(models.manifest.metrics_json);
  return j.dump();
}

std::string RunTeachMeFinetune(const TeachMeFinetuneCliOptions& o, const TeachMeProgress& progress) {
  if (o.models.empty()) ThrowUserError("--models", "", "missing: name a model folder (teachme pretrain)");
  RefuseExisting(o.out, o.overwrite, "--out");
  if (o.update_every < 1) ThrowUserError("--update-every", "", "must be >= 1");
  if (o.actions_per_frame < 1 || o.actions_per_frame > 1024) ThrowUserError("--actions-per-frame", "", "must be 1..1024");
  if (o.eval_frames < 0 || o.eval_frames > 100000) ThrowUserError("--eval-frames", "", "must be 0..100000 per class");
  TeachMeModels models = LoadTeachMeModels(o.models);
  if (!o.policy_script.empty()) ImportPolicyScript(models, o.policy_script);
  const std::vector<TaughtRow> rows = ReadTaughtCsv(o.taught);
  if (rows.empty()) ThrowUserError(o.taught, "", "no taught frames (rows after the header)");
  const SkeletonFrameSet taught = LoadTaughtFrames(o.taught, rows);
  const RobotModel nao = LoadUrdf(NaoUrdfPath());
  std::shared_ptr<const TeachMeEvaluator> evaluator;
  if (o.eval_frames > 0) {
    Report(progress, "evaluation set", 0.0);
    auto set = std::make_shared<const SkeletonFrameSet>(MakeEvaluationSet(nao, o.eval_frames, o.seed));
    evaluator = std::make_shared<const TeachMeEvaluator>(nao, set, models.skeleton_vae);
  }
  TeachSessionOptions so;
  so.update_every = o.update_every;
  so.phase3.actions_per_frame = o.actions_per_frame;
  so.seed = o.seed;
  so.async = false;
  so.source = fs::absolute(o.taught).lexically_normal().string();
  TeachingSession session(models, so, evaluator);
  Report(progress, "phase3", 0.0, RowLine(session.updates().back()));
  const Eigen::MatrixXd z_s = models.encodeSkeletons(taught.features);
  for (int i = 0; i < taught.rows(); ++i) {
    if (session.confirm(z_s.row(i).transpose(), taught.teacher.row(i).transpose()))
      Report(progress, "phase3", double(i + 1) / taught.rows(), RowLine(session.updates().back()));
  }
  const size_t before = session.updates().size();
  session.flush();
  if (session.updates().size() > before) Report(progress, "phase3", 1.0, RowLine(session.updates().back()));
  const TeachMeModels result = session.result();
  SaveTeachMeModels(result, o.out, o.overwrite);
  json j = json::parse(TeachUpdatesToJson(session.updates()));
  j["models"] = o.out;
  j["frames_taught"] = result.manifest.frames_taught;
  j["policy_script"] = result.policy_script ? json((fs::path(o.out) / "policy_script.pt").string()) : json(nullptr);
  return j.dump();
}

std::string RunTeachMeTeach(const TeachMeTeachCliOptions& o, const TeachMeProgress& progress) {
  const TeachMeTeachConfig& c = o.config;
  if (!c.models_out.empty()) RefuseExisting(c.models_out, c.overwrite, "--out");
  if (!o.record_dir.empty()) RefuseExisting(o.record_dir, c.overwrite, "--record");
  json j;
  if (o.record_dir.empty()) {
    ValidateTeachMeTeachConfig(c, "teachbench teachme teach", [](const std::string& key) {
      std::string option = "--" + key;
      for (char& ch : option)
        if (ch == '_') ch = '-';
      return option;
    });
    TeachMeTeachSetup setup = MakeTeachMeTeachSetup(c);  // bad input fails here, before any progress line
    const int updates = (c.frames + c.update_every - 1) / c.update_every;
    TeachMeTeachResult r = RunTeachMeTeachDirect(setup, false, [&](const TeachUpdateRow& row) {
      Report(progress, "phase3", updates ? double(row.taught) / c.frames : 1.0, RowLine(row));
    });
    if (!c.models_out.empty()) SaveTeachMeModels(*r.models, c.models_out, c.overwrite);
    j = json::parse(TeachUpdatesToJson(r.updates));
  } else {
    const ReplayScript script = TeachMeTeachRunScript(c, o.scene);
    ReplayRunOptions ro;
    ro.overwrite = c.overwrite;
    ro.sync_to_disk = true;
    ro.origin = "teachme teach";
    ro.progress = [&](double f) { Report(progress, "phase3", f); };
    std::string summary;
    ro.on_end = [&summary](const Task& task, const Simulation&) { summary = task.summaryJson(); };
    const ReplayResult r = RunScript(script, o.record_dir, ro);
    if (!r.status.ok()) ThrowUserError(o.record_dir, "", "the teaching run did not finish: " + r.status.text());
    j = json::parse(summary);
    j["recording"] = r.dir;
  }
  j["models_out"] = c.models_out.empty() ? json(nullptr) : json(c.models_out);
  return j.dump();
}

std::string RunTeachMeEvaluate(const TeachMeEvaluateCliOptions& o, const TeachMeProgress& progress) {
  if (o.models.empty()) ThrowUserError("--models", "", "missing: name a model folder");
  if (o.eval_frames < 1 || o.eval_frames > 100000) ThrowUserError("--eval-frames", "", "must be 1..100000 per class");
  const TeachMeModels models = LoadTeachMeModels(o.models);
  const RobotModel nao = LoadUrdf(NaoUrdfPath());
  Lp2Reward reward(nao);
  json j;
  j["models"] = o.models;
  j["phase"] = models.manifest.phase;
  j["frames_taught"] = models.manifest.frames_taught;
  if (o.clips.empty()) {
    Report(progress, "evaluation set", 0.0);
    const SkeletonFrameSet set = MakeEvaluationSet(nao, o.eval_frames, o.seed);
    Report(progress, "evaluate", 0.5);
    const TeachMeEvaluation e = EvaluatePoses(set, models.predict(set.features), reward);
    j["evaluation_set"] = {{"source", "generated, held-out subjects"},
                           {"subjects", {TeachMeSubjects::kEvalFirst, TeachMeSubjects::kEvalFirst + TeachMeSubjects::kEvalCount - 1}},
                           {"frames_per_class", o.eval_frames},
                           {"seed", o.seed}};
    j["evaluation"] = json::parse(TeachMeEvaluationToJson(e));
  } else {
    j["clips"] = json::array();
    double sum = 0.0;
    int frames = 0;
    std::vector<SkeletonFrameSet> sets;  // all read first: a bad file fails before any progress line
    for (const std::string& clip : o.clips) {
      sets.push_back(LoadFrameSet(clip));
      if (sets.back().rows() == 0) ThrowUserError(clip, "", "no kept frames to evaluate (see teachbench skeleton info)");
    }
    for (size_t k = 0; k < o.clips.size(); ++k) {
      Report(progress, "evaluate", double(k) / o.clips.size());
      const SkeletonFrameSet& set = sets[k];
      const TeachMeEvaluation e = EvaluatePoses(set, models.predict(set.features), reward);
      j["clips"].push_back({{"file", o.clips[k]},
                            {"frames", e.all.frames},
                            {"L_p2", e.all.L_p2},
                            {"clamped_fraction", e.all.clamped_fraction}});
      sum += e.all.L_p2 * e.all.frames;
      frames += e.all.frames;
    }
    j["evaluation"] = {{"frames", frames}, {"L_p2", sum / frames}};
  }
  Report(progress, "evaluate", 1.0);
  return j.dump();
}

}  // namespace tb
