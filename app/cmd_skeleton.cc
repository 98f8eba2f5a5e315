// `teachbench skeleton info|calibrate|generate`: NTU RGB+D skeleton clips
// (the TeachMe workflow): what a file holds, the calibrated frames as CSV, and
// generated clips with the teacher's NAO poses.
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/cli_util.h"
#include "app/command.h"
#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/generator.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/core/atomic_file.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

void refuseOverwrite(const std::string& path, bool overwrite) {
  if (!overwrite && tb::Exists(path)) ThrowUserError(path, "", "already exists; pass --overwrite to replace it");
}

std::string bodyIdText(uint64_t id) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%" PRIu64, id);
  return buf;
}

void printInfo(const std::string& path, const SkeletonClip& clip, const CalibratedClip& calibrated) {
  const SkeletonClipInfo& i = clip.info;
  std::printf("%s: %d frames, %d valid\n", path.c_str(), i.frames, i.valid_frames);
  std::printf("dropped: %d without the main body, %d with an untracked shoulder/elbow/wrist, %d with an arm bone "
              "length jump\n",
              i.dropped_no_main_body, i.dropped_untracked_arm_joint, i.dropped_bone_length_jump);
  std::printf("bodies seen: %zu\n", i.bodies.size());
  for (const SeenBody& b : i.bodies)
    std::printf("  body %s: %d frames%s\n", bodyIdText(b.body_id).c_str(), b.frames,
                i.has_main_body && b.body_id == i.main_body_id ? " (main)" : "");
  if (!i.has_main_body) std::printf("main body: none (no frame has a body)\n");
  if (!calibrated.degenerate.empty())
    std::printf("calibration: %zu kept frames are degenerate (torso on pelvis or shoulders along the spine)\n",
                calibrated.degenerate.size());
}

}  // namespace

void RegisterSkeletonCommands(CLI::App& app, CommandRegistry& reg) {
  auto* sk = app.add_subcommand("skeleton", "NTU RGB+D skeleton clips: inspect, calibrate into the NAO frame, generate");
  sk->require_subcommand(1);

  // skeleton info FILE [--json]
  struct InfoOpt {
    std::string file;
    bool json = false;
  };
  auto io = std::make_shared<InfoOpt>();
  auto* info = sk->add_subcommand("info", "Frames, valid frames, dropped frames by reason, bodies seen, the main body");
  info->add_option("FILE", io->file, "NTU .skeleton file")->required();
  info->add_flag("--json", io->json, "Print one JSON object");
  reg.add(info, [io] {
    SkeletonClip clip = LoadSkeletonClip(io->file);
    CalibratedClip calibrated = CalibrateClip(clip);
    if (io->json) std::printf("%s\n", SkeletonInfoJson(io->file, clip, calibrated).c_str());
    else printInfo(io->file, clip, calibrated);
    return 0;
  });

  // skeleton calibrate FILE --out OUT.csv
  struct CalOpt {
    std::string file, out;
    bool overwrite = false;
  };
  auto co = std::make_shared<CalOpt>();
  auto* cal = sk->add_subcommand("calibrate",
                                 "Write the main body's kept frames in the NAO frame (torso origin, x forward, y left, "
                                 "z up) as CSV: frame,j1_x,...,j25_z");
  cal->add_option("FILE", co->file, "NTU .skeleton file")->required();
  cal->add_option("--out", co->out, "CSV to write")->required();
  cal->add_flag("--overwrite", co->overwrite, "Replace an existing --out");
  reg.add(cal, [co] {
    refuseOverwrite(co->out, co->overwrite);
    SkeletonClip clip = LoadSkeletonClip(co->file);
    CalibratedClip calibrated = CalibrateClip(clip);
    EnsureParent(co->out);
    WriteCalibratedCsv(co->out, calibrated.frames);
    std::printf("%s: %zu calibrated frames (of %d in %s; %d dropped by the filter, %zu degenerate)\n", co->out.c_str(),
                calibrated.frames.size(), clip.info.frames, co->file.c_str(), clip.info.frames - clip.info.valid_frames,
                calibrated.degenerate.size());
    for (const auto& [frame, status] : calibrated.degenerate)
      std::printf("  frame %d left out: %s\n", frame, CalibrationStatusName(status));
    return 0;
  });

  // skeleton generate --motion waving|saluting --frames N [--subject K] [--seed S] --out FILE [--teacher CSV]
  struct GenOpt {
    SkeletonGeneratorOptions g;
    std::string motion, out, teacher;
    bool overwrite = false, clean = false, json = false;
  };
  auto go = std::make_shared<GenOpt>();
  auto* gen = sk->add_subcommand("generate",
                                 "Generate an NTU-format clip of a person waving or saluting, with the teacher's NAO "
                                 "poses");
  gen->add_option("--motion", go->motion, "waving | saluting")->required();
  gen->add_option("--frames", go->g.frames, "Frames (30 per second)")->required();
  gen->add_option("--subject", go->g.subject, "Subject number (body and style), >= 1")->capture_default_str();
  gen->add_option("--seed", go->g.seed, "Seed of the clip's randomness (placement, noise, glitches)")
      ->capture_default_str();
  gen->add_option("--out", go->out, ".skeleton file to write")->required();
  gen->add_option("--teacher", go->teacher, "Teacher CSV to write: frame, then the 10 NAO joints (rad)");
  gen->add_option("--jitter", go->g.jitter_m, "RMS joint jitter (m)")->capture_default_str();
  gen->add_option("--glitch-rate", go->g.glitch_rate, "Chance per frame of a corrupted arm joint")
      ->capture_default_str();
  gen->add_flag("--clean", go->clean, "No jitter, glitches, empty frames or passer-by");
  gen->add_flag("--overwrite", go->overwrite, "Replace existing output files");
  gen->add_flag("--json", go->json, "Print one JSON object");
  reg.add(gen, [go] {
    SkeletonGeneratorOptions g = go->g;
    g.motion = ParseSkeletonMotion(go->motion, "--motion");
    if (go->clean) {
      g.jitter_m = 0;
      g.glitch_rate = 0;
      g.passer_by_probability = 0;
      g.empty_start_probability = 0;
    }
    refuseOverwrite(go->out, go->overwrite);
    if (!go->teacher.empty()) refuseOverwrite(go->teacher, go->overwrite);
    RobotModel nao = LoadUrdf(NaoUrdfPath());
    GeneratedClip clip = GenerateSkeletonClip(nao, g);
    EnsureParent(go->out);
    WriteNtuSkeleton(go->out, clip.clip);
    if (!go->teacher.empty()) {
      EnsureParent(go->teacher);
      WriteTeacherCsv(go->teacher, clip.teacher);
    }
    if (go->json) {
      nlohmann::json j;
      j["file"] = go->out;
      j["teacher"] = go->teacher.empty() ? nlohmann::json(nullptr) : nlohmann::json(go->teacher);
      j["motion"] = SkeletonMotionName(g.motion);
      j["frames"] = g.frames;
      j["subject"] = g.subject;
      j["seed"] = g.seed;
      j["main_body_id"] = clip.main_body_id;
      j["glitch_frames"] = clip.glitch_frames;
      j["empty_frames"] = clip.empty_frames;
      j["passer_by_frames"] = clip.passer_by_frames;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s: %d frames of %s (subject %d, seed %" PRIu64 "), main body %s; %zu glitch frames, %zu empty, "
                  "passer-by in %d\n",
                  go->out.c_str(), g.frames, SkeletonMotionName(g.motion), g.subject, g.seed,
                  bodyIdText(clip.main_body_id).c_str(), clip.glitch_frames.size(), clip.empty_frames.size(),
                  clip.passer_by_frames);
      if (!go->teacher.empty()) std::printf("%s: teacher poses (frame + 10 NAO joints)\n", go->teacher.c_str());
    }
    return 0;
  });
}

}  // namespace tb
