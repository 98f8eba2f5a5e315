// How well TeachMe's predictions psi_r(pi(rho_s(x_s))) imitate and how close
// they are to the teacher: TeachMe's Fig. 6 (the average L_p2 over an
// evaluation set, per class) and what its Fig. 7 shows only in pictures (the
// distance to the teacher's poses: mean joint error, the wrist yaw alone, and
// the average L_p3).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/workflows/teachme/datasets.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/rewards.h"

namespace tb {

// Means over the frames of one class (or all).
struct TeachMeMetrics {
  int frames = 0;
  double L_p2 = 0.0;  // of the robot's pose (the prediction clamped to the limits, as FK sees it)
  // Against the teacher (0 when the set has no teacher poses):
  double L_p3 = 0.0;               // exp(-2 ||psi_r(pi(z_s)) - x_gt||), the prediction as decoded (eq. 4-5)
  double teacher_error_rad = 0.0;  // mean |q - x_gt| over the 10 joints, q clamped to the limits
  double wrist_yaw_error_rad = 0.0;  // the same over LWristYaw and RWristYaw alone
  double clamped_fraction = 0.0;   // share of predictions with a joint outside the limits
};

struct TeachMeEvaluation {
  bool has_teacher = false;
  TeachMeMetrics all, waving, saluting;
};

// Metrics of predicted poses (rows x 10, raw decoder output, rows matching
// `set`) against the set's skeletons and teacher poses.
TeachMeEvaluation EvaluatePoses(const SkeletonFrameSet& set, const Eigen::MatrixXd& poses, Lp2Reward& reward);

// A fixed evaluation set with its skeleton latents cached (rho_s does not change
// after phase 1). Copies share the set; each copy has its own FK buffers, so a
// copy can evaluate on a worker thread.
class TeachMeEvaluator {
 public:
  TeachMeEvaluator(const RobotModel& nao, std::shared_ptr<const SkeletonFrameSet> set, const Vae& skeleton_vae);

  TeachMeEvaluation evaluate(const GaussianPolicy& policy, const Vae& nao_vae);
  TeachMeEvaluation evaluate(const TeachMeModels& models) { return evaluate(models.policy, models.nao_vae); }
  const SkeletonFrameSet& set() const { return *set_; }
  const Eigen::MatrixXd& latents() const { return *z_s_; }

 private:
  std::shared_ptr<const SkeletonFrameSet> set_;
  std::shared_ptr<const Eigen::MatrixXd> z_s_;
  Lp2Reward reward_;
};

// The held-out evaluation set: generated clips of the evaluation subjects
// (TeachMeSubjects::kEval*), `frames_per_class` per class (the paper: 5k).
SkeletonFrameSet MakeEvaluationSet(const RobotModel& nao, int frames_per_class, std::uint64_t seed = 1);

// {"frames", "L_p2", "L_p3", "teacher_error_rad", "wrist_yaw_error_rad",
//  "clamped_fraction", "per_class": {"waving": {...}, "saluting": {...}}}
// (without the teacher keys when the set has none).
std::string TeachMeEvaluationToJson(const TeachMeEvaluation& evaluation);

}  // namespace tb
