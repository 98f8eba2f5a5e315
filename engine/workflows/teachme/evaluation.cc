#include "engine/workflows/teachme/evaluation.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

namespace tb {

using nlohmann::json;

namespace {

struct Sums {
  int n = 0, clamped = 0;
  double lp2 = 0, lp3 = 0, err = 0, wrist = 0;
  TeachMeMetrics metrics(bool teacher) const {
    TeachMeMetrics m;
    m.frames = n;
    if (n == 0) return m;
    m.L_p2 = lp2 / n;
    m.clamped_fraction = double(clamped) / n;
    if (teacher) {
      m.L_p3 = lp3 / n;
      m.teacher_error_rad = err / n;
      m.wrist_yaw_error_rad = wrist / n;
    }
    return m;
  }
};

}  // namespace

TeachMeEvaluation EvaluatePoses(const SkeletonFrameSet& set, const Eigen::MatrixXd& poses, Lp2Reward& reward) {
  if (poses.rows() != set.rows() || poses.cols() != kNaoArmJointCount)
    throw std::invalid_argument("EvaluatePoses: one 10-joint pose per frame of the set");
  const NaoArmKinematics& nao = reward.kinematics();
  Sums all, by_class[2];
  Eigen::VectorXd q(kNaoArmJointCount), clamped(kNaoArmJointCount);
  for (int i = 0; i < set.rows(); ++i) {
    q = poses.row(i).transpose();
    const Lp2Result r = reward.evaluate(set.calibrated[size_t(i)], q);
    Sums& c = by_class[set.motion[size_t(i)] == SkeletonMotion::kWaving ? 0 : 1];
    for (Sums* s : {&all, &c}) {
      ++s->n;
      s->lp2 += r.L_p2;
      if (r.clamped_joints) ++s->clamped;
    }
    if (set.hasTeacher()) {
      for (int j = 0; j < kNaoArmJointCount; ++j) clamped[j] = std::clamp(q[j], nao.lower()[j], nao.upper()[j]);
      const auto gt = set.teacher.row(i);
      const double lp3 = std::exp(-2.0 * (q.transpose() - gt).norm());
      const double err = (clamped.transpose() - gt).cwiseAbs().mean();
      const double wrist =
          0.5 * (std::abs(clamped[kLWristYaw] - gt[kLWristYaw]) + std::abs(clamped[kRWristYaw] - gt[kRWristYaw]));
      for (Sums* s : {&all, &c}) {
        s->lp3 += lp3;
        s->err += err;
        s->wrist += wrist;
      }
    }
  }
  TeachMeEvaluation e;
  e.has_teacher = set.hasTeacher();
  e.all = all.metrics(e.has_teacher);
  e.waving = by_class[0].metrics(e.has_teacher);
  e.saluting = by_class[1].metrics(e.has_teacher);
  return e;
}

TeachMeEvaluator::TeachMeEvaluator(const RobotModel& nao, std::shared_ptr<const SkeletonFrameSet> set,
                                   const Vae& skeleton_vae)
    : set_(std::move(set)), reward_(nao) {
  z_s_ = std::make_shared<const Eigen::MatrixXd>(skeleton_vae.encode(set_->features));
}

TeachMeEvaluation TeachMeEvaluator::evaluate(const GaussianPolicy& policy, const Vae& nao_vae) {
  return EvaluatePoses(*set_, nao_vae.decode(policy.actBatch(*z_s_)), reward_);
}

SkeletonFrameSet MakeEvaluationSet(const RobotModel& nao, int frames_per_class, std::uint64_t seed) {
  GeneratedFrameSetOptions g;
  g.frames_per_class = frames_per_class;
  g.first_subject = TeachMeSubjects::kEvalFirst;
  g.subjects = TeachMeSubjects::kEvalCount;
  g.seed = seed * 1000 + 33;
  return GenerateFrameSet(nao, g);
}

namespace {

json MetricsJson(const TeachMeMetrics& m, bool teacher) {
  json j;
  j["frames"] = m.frames;
  j["L_p2"] = m.L_p2;
  if (teacher) {
    j["L_p3"] = m.L_p3;
    j["teacher_error_rad"] = m.teacher_error_rad;
    j["wrist_yaw_error_rad"] = m.wrist_yaw_error_rad;
  }
  j["clamped_fraction"] = m.clamped_fraction;
  return j;
}

}  // namespace

std::string TeachMeEvaluationToJson(const TeachMeEvaluation& e) {
  json j = MetricsJson(e.all, e.has_teacher);
  j["per_class"] = json::object();
  if (e.waving.frames) j["per_class"]["waving"] = MetricsJson(e.waving, e.has_teacher);
  if (e.saluting.frames) j["per_class"]["saluting"] = MetricsJson(e.saluting, e.has_teacher);
  return j.dump();
}

}  // namespace tb
