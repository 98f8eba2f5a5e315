// `teachbench teachme score`: TeachMe's L_p2 (seed 002, eqs. 1-2) of a NAO
// pose against one frame of a skeleton clip (workflow A).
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

namespace tb {

void RegisterTeachMeCommands(CLI::App& app, CommandRegistry& reg) {
  auto* tm = app.add_subcommand("teachme", "TeachMe (workflow A): rewards of NAO poses against skeletons");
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
    SkeletonClip clip = LoadSkeletonClip(so->skeleton);
    const std::string place = "frame " + std::to_string(so->frame);
    if (so->frame < 0 || so->frame >= clip.info.frames)
      ThrowUserError(so->skeleton, place, "no such frame: the file has " + std::to_string(clip.info.frames) +
                                              " frames (0-based --frame)");
    const SkeletonFrame* kept = nullptr;
    for (const SkeletonFrame& f : clip.frames)
      if (f.frame == so->frame) kept = &f;
    if (!kept) {
      for (const auto& [f, reason] : clip.dropped)
        if (f == so->frame)
          ThrowUserError(so->skeleton, place,
                         std::string("dropped by the filter (") + DropReasonName(reason) + "); pick a kept frame");
      ThrowUserError(so->skeleton, place, "not a kept frame");
    }
    SkeletonJoints calibrated;
    CalibrationStatus status = CalibrateSkeleton(kept->joints, calibrated);
    if (status != CalibrationStatus::kOk)
      ThrowUserError(so->skeleton, place, std::string("cannot calibrate this frame: ") + CalibrationStatusName(status));
    RobotModel nao = LoadUrdf(NaoUrdfPath());
    Lp2Reward reward(nao);
    Lp2Result r = reward.evaluate(calibrated, q);
    if (so->json) {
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
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("L_p2 %.6f  delta ur %.4f  lr %.4f  ul %.4f  ll %.4f rad\n", r.L_p2, r.delta_rad[0], r.delta_rad[1],
                  r.delta_rad[2], r.delta_rad[3]);
      if (r.clamped_joints)
        std::printf("clamped to the NAO limits before FK: %s\n", ClampedJointNames(r.clamped_joints).c_str());
    }
    return 0;
  });
}

}  // namespace tb
