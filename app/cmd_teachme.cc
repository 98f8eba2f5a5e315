// `teachbench teachme score|pretrain|finetune|teach|replay|evaluate` (TeachMe, n.d.):
// L_p2 of a NAO pose against a skeleton frame, and the three
// learning phases with their model folders. The work is in
// engine/workflows/teachme/teachme_cli.h; this file parses and prints.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/command.h"
#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/teachme/rewards.h"
#include "engine/workflows/teachme/session.h"
#include "engine/workflows/teachme/teachme_cli.h"

namespace tb {

namespace {

// Progress on stderr: a bar redrawn in place on a terminal, otherwise one line
// when a stage starts; the loss and reward lines in both cases.
class TeachMeProgressPrinter {
 public:
  TeachMeProgressPrinter() : tty_(::isatty(::fileno(stderr)) == 1) {}
  ~TeachMeProgressPrinter() { clear(); }
  void operator()(const std::string& stage, double fraction, const std::string& line) {
    if (stage != stage_) {
      stage_ = stage;
      if (!tty_) std::fprintf(stderr, "[%s]\n", stage.c_str());
    }
    if (!line.empty()) {
      clear();
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    if (tty_) draw(fraction, !line.empty());
    std::fflush(stderr);
  }

 private:
  void draw(double fraction, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    constexpr int kWidth = 30;
    const int filled = int(std::clamp(fraction, 0.0, 1.0) * kWidth);
    char bar[kWidth + 1];
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    std::fprintf(stderr, "\r[%s] %-14s %3d%%", bar, stage_.c_str(), int(std::clamp(fraction, 0.0, 1.0) * 100));
    drawn_ = true;
  }
  void clear() {
    if (tty_ && drawn_) std::fprintf(stderr, "\r%60s\r", "");
    drawn_ = false;
  }
  bool tty_;
  bool drawn_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
};

// The update table as text.
void PrintUpdates(const nlohmann::json& j) {
  std::printf("%8s %8s %8s %14s %14s\n", "taught", "L_p2", "L_p3", "teacher err", "wrist yaw err");
  for (const auto& u : j["updates"]) {
    auto num = [&u](const char* k) { return u[k].is_number() ? u[k].get<double>() : 0.0; };
    std::printf("%8ld %8.4f %8.4f %10.4f rad %10.4f rad\n", u["taught"].get<long>(), num("L_p2"), num("L_p3"),
                num("teacher_error_rad"), num("wrist_yaw_error_rad"));
  }
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

void RegisterTeachMeCommands(CLI::App& app, CommandRegistry& reg) {
  auto* tm = app.add_subcommand("teachme",
                                "TeachMe: rewards, the three learning phases, teaching, evaluation");
  tm->require_subcommand(1);

  struct ScoreOpt {
    std::string skeleton, q = "{}";
    int frame = 0;
    bool json = false;
  };
  auto so = std::make_shared<ScoreOpt>();
  auto* score = tm->add_subcommand("score", "L_p2 and the four segment angles of a NAO pose against a skeleton frame");
  score->add_option("--skeleton", so->skeleton, "NTU .skeleton file")->required();
  score->add_option("--frame", so->frame, "Frame: 0-based index in the file")->required();
  score->add_option("--q", so->q, "NAO arm joints (rad) as JSON, e.g. '{\"LShoulderPitch\": 0.3}'; missing joints are 0")
      ->capture_default_str();
  score->add_flag("--json", so->json, "Print one JSON object");
  reg.add(score, [so] {
    const Eigen::VectorXd q = ParseNaoArmPoseJson(so->q, "--q");
    const Lp2Result r = RunTeachMeScore(so->skeleton, so->frame, q);
    if (so->json) {
      std::printf("%s\n", TeachMeScoreJson(r).c_str());
    } else {
      std::printf("L_p2 %.6f  delta ur %.4f  lr %.4f  ul %.4f  ll %.4f rad\n", r.L_p2, r.delta_rad[0], r.delta_rad[1],
                  r.delta_rad[2], r.delta_rad[3]);
      if (r.clamped_joints)
        std::printf("clamped to the NAO limits before FK: %s\n", ClampedJointNames(r.clamped_joints).c_str());
    }
    return 0;
  });

  // teachme pretrain --out MODELS [--frames 500000] [--seed S]
  struct PretrainOpt {
    TeachMePretrainCliOptions o;
    bool json = false;
  };
  auto po = std::make_shared<PretrainOpt>();
  auto* pre = tm->add_subcommand("pretrain",
                                 "Phases 1 and 2 on generated data: the skeleton and NAO VAEs, then PPO on L_p2; "
                                 "writes a model folder");
  pre->add_option("--out", po->o.out, "Model folder to write")->required();
  pre->add_option("--frames", po->o.frames, "Phase-2 frames (the paper: 500000); fewer scale phase 1 down too")
      ->capture_default_str();
  pre->add_option("--seed", po->o.seed, "Seed of the data and every network")->capture_default_str();
  pre->add_option("--eval-frames", po->o.eval_frames, "Held-out evaluation frames per class afterwards (0: none)")
      ->capture_default_str();
  pre->add_flag("--overwrite", po->o.overwrite, "Replace an existing --out");
  pre->add_flag("--json", po->json, "Print one JSON object");
  reg.add(pre, [po] {
    TeachMeProgressPrinter printer;
    const nlohmann::json j = nlohmann::json::parse(RunTeachMePretrain(po->o, std::ref(printer)));
    if (po->json) std::printf("%s\n", j.dump(2).c_str());
    else
      std::printf("%s: phases 1-2 in %.1f s; phase 2 last batch L_p2 %.4f (mean action)\n", po->o.out.c_str(),
                  j["seconds"].get<double>(), j["phase2"]["last_batch"]["L_p2_of_mean"].get<double>());
    return 0;
  });

  // teachme finetune --models MODELS --taught TAUGHT.csv --out MODELS2
  struct FinetuneOpt {
    TeachMeFinetuneCliOptions o;
    bool json = false;
  };
  auto fo = std::make_shared<FinetuneOpt>();
  auto* fin = tm->add_subcommand("finetune", "Phase 3: PPO on L_p3 over taught frames (TAUGHT.csv: clip,frame + 10 joints)");
  fin->add_option("--models", fo->o.models, "Model folder (teachme pretrain)")->required();
  fin->add_option("--taught", fo->o.taught, "Taught frames CSV: clip,frame,LShoulderPitch,...,RWristYaw")->required();
  fin->add_option("--out", fo->o.out, "Model folder to write")->required();
  fin->add_option("--update-every", fo->o.update_every, "Frames per update (the paper: 64)")->capture_default_str();
  fin->add_option("--actions-per-frame", fo->o.actions_per_frame, "Sampled actions per taught frame in an update")
      ->capture_default_str();
  fin->add_option("--eval-frames", fo->o.eval_frames, "Generated evaluation frames per class after each update (0: none)")
      ->capture_default_str();
  fin->add_option("--seed", fo->o.seed, "Seed of the updates")->capture_default_str();
  fin->add_option("--policy-script", fo->o.policy_script,
                  "Start from this TorchScript actor (torch.jit.script of the 2x64 actor); saved back fine-tuned");
  fin->add_flag("--overwrite", fo->o.overwrite, "Replace an existing --out");
  fin->add_flag("--json", fo->json, "Print one JSON object");
  reg.add(fin, [fo] {
    TeachMeProgressPrinter printer;
    const nlohmann::json j = nlohmann::json::parse(RunTeachMeFinetune(fo->o, std::ref(printer)));
    if (fo->json) std::printf("%s\n", j.dump(2).c_str());
    else {
      PrintUpdates(j);
      std::printf("%s: %ld frames taught\n", fo->o.out.c_str(), j["frames_taught"].get<long>());
    }
    return 0;
  });

  // teachme teach --models MODELS --teacher generated --frames 1024 [--update-every 64] --out MODELS2 --json
  struct TeachOpt {
    TeachMeTeachCliOptions o;
    bool json = false;
  };
  auto to = std::make_shared<TeachOpt>();
  auto* teach = tm->add_subcommand("teach",
                                   "A scripted teaching session: the teacher answers each generated frame with its "
                                   "known pose; phase-3 updates every batch, each evaluated");
  teach->add_option("--models", to->o.config.models_dir, "Model folder (teachme pretrain)")->required();
  teach->add_option("--teacher", to->o.config.teacher, "generated: the scripted teacher over generated frames")
      ->required();
  teach->add_option("--frames", to->o.config.frames, "Frames to teach")->capture_default_str();
  teach->add_option("--update-every", to->o.config.update_every, "Frames per update (the paper: 64)")
      ->capture_default_str();
  teach->add_option("--out", to->o.config.models_out, "Model folder to write after teaching");
  teach->add_option("--record", to->o.record_dir,
                    "Run in the nao_teaching scene (physics, the robot following the frames) and record here");
  teach->add_option("--scene", to->o.scene, "Scene for --record")->capture_default_str();
  teach->add_option("--eval-frames", to->o.config.eval_frames, "Held-out evaluation frames per class (the paper: 5000)")
      ->capture_default_str();
  teach->add_option("--motions", to->o.config.motions, "both | waving | saluting")->capture_default_str();
  teach->add_option("--actions-per-frame", to->o.config.actions_per_frame, "Sampled actions per taught frame")
      ->capture_default_str();
  teach->add_option("--seed", to->o.config.seed, "Seed of the frames and the updates")->capture_default_str();
  teach->add_option("--frame-period", to->o.config.frame_period_s, "Simulated seconds per frame (--record)")
      ->capture_default_str();
  teach->add_option("--policy-script", to->o.config.policy_script, "Start from this TorchScript actor");
  teach->add_flag("--overwrite", to->o.config.overwrite, "Replace existing outputs");
  teach->add_flag("--json", to->json, "Print one JSON object");
  reg.add(teach, [to] {
    TeachMeProgressPrinter printer;
    const nlohmann::json j = nlohmann::json::parse(RunTeachMeTeach(to->o, std::ref(printer)));
    if (to->json) std::printf("%s\n", j.dump(2).c_str());
    else PrintUpdates(j);
    return 0;
  });

  // teachme replay SESSION --out MODELS2 [--taught TAUGHT.csv] [--overwrite] --json
  struct ReplayOpt {
    std::string session, out, taught, recording;
    bool overwrite = false, json = false;
  };
  auto ro = std::make_shared<ReplayOpt>();
  auto* rp = tm->add_subcommand("replay",
                                "Replay a teaching session's journal headless (1 thread): the session's policy, bit for "
                                "bit, and/or its taught frames as TAUGHT.csv");
  rp->add_option("session", ro->session, "Teaching session folder (session.json + journal.tbj)")->required();
  rp->add_option("--out", ro->out, "Model folder to write (the session's phase-3 models)");
  rp->add_option("--taught", ro->taught, "Write the taught frames as the TAUGHT.csv `teachme finetune` reads");
  rp->add_option("--recording", ro->recording,
                 "Write the taught dataset as a recording folder (teachbench export DIR --format csv|hdf5|json)");
  rp->add_flag("--overwrite", ro->overwrite, "Replace an existing --out model folder or --recording");
  rp->add_flag("--json", ro->json, "Print one JSON object");
  reg.add(rp, [ro] {
    if (ro->out.empty() && ro->taught.empty() && ro->recording.empty())
      ThrowUserError("--out", "", "give --out MODELS2, --taught TAUGHT.csv and/or --recording DIR");
    nlohmann::json j = nlohmann::json::parse(
        ReplayTeachMeSession(ro->session, ro->out, ro->overwrite, ro->taught, ro->recording));
    if (ro->json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    if (j.contains("torn")) std::fprintf(stderr, "warning: %s\n", j["torn"].get<std::string>().c_str());
    std::printf("%s: %ld frames taught, %d skipped, %d updates (%ld frames)%s%s\n", ro->session.c_str(),
                j["frames_taught"].get<long>(), j["skipped"].get<int>(), j["updates"].get<int>(),
                j["frames_in_updates"].get<long>(), ro->out.empty() ? "" : (" -> " + ro->out).c_str(),
                ro->taught.empty() ? "" : (", taught frames -> " + ro->taught).c_str());
    return 0;
  });

  // teachme evaluate --models MODELS [--clips ...] --json
  struct EvalOpt {
    TeachMeEvaluateCliOptions o;
    std::string clips;
    bool json = false;
  };
  auto eo = std::make_shared<EvalOpt>();
  auto* ev = tm->add_subcommand("evaluate",
                                "Average L_p2 (TeachMe, n.d., Fig. 6), L_p3 and the teacher error on held-out generated "
                                "frames, or L_p2 on skeleton files");
  ev->add_option("--models", eo->o.models, "Model folder")->required();
  ev->add_option("--clips", eo->clips, "Skeleton files to evaluate instead (comma-separated)");
  ev->add_option("--eval-frames", eo->o.eval_frames, "Generated frames per class (the paper: 5000)")->capture_default_str();
  ev->add_option("--seed", eo->o.seed, "Seed of the evaluation set")->capture_default_str();
  ev->add_flag("--json", eo->json, "Print one JSON object");
  reg.add(ev, [eo] {
    TeachMeEvaluateCliOptions o = eo->o;
    o.clips = SplitList(eo->clips);
    TeachMeProgressPrinter printer;
    const nlohmann::json j = nlohmann::json::parse(RunTeachMeEvaluate(o, std::ref(printer)));
    if (eo->json) {
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    const nlohmann::json& e = j["evaluation"];
    std::printf("%s (phase %d, %ld frames taught): %d frames, L_p2 %.4f", o.models.c_str(), j["phase"].get<int>(),
                j["frames_taught"].get<long>(), e["frames"].get<int>(), e["L_p2"].get<double>());
    if (e.contains("L_p3"))
      std::printf(", L_p3 %.4f, teacher error %.4f rad, wrist yaw error %.4f rad", e["L_p3"].get<double>(),
                  e["teacher_error_rad"].get<double>(), e["wrist_yaw_error_rad"].get<double>());
    std::printf("\n");
    if (e.contains("per_class"))
      for (const auto& [name, c] : e["per_class"].items())
        std::printf("  %-9s %5d frames  L_p2 %.4f  L_p3 %.4f  teacher error %.4f rad  wrist yaw error %.4f rad\n",
                    name.c_str(), c["frames"].get<int>(), c["L_p2"].get<double>(), c["L_p3"].get<double>(),
                    c["teacher_error_rad"].get<double>(), c["wrist_yaw_error_rad"].get<double>());
    return 0;
  });
}

}  // namespace tb
