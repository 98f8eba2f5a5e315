#include "engine/workflows/bed_bathing/compliance.h"

#include <algorithm>

namespace tb {

void UpdateComplianceOffset(const ComplianceSettings& c, const ComplianceMeasurement& m, bool lifted, double period,
                            double task_step_s, PersonProximity& proximity, const Eigen::Isometry3d& command_pose,
                            Eigen::Vector3d& offset) {
  const double task_fraction = period / task_step_s;  // of the thesis's per-step moves
  if (c.retreat && m.force_N > c.force_limit_N) {
    offset += c.retreat_step_m * task_fraction * m.normal;
  } else if (c.approach && !m.contact && !lifted) {
    // gap of the command (the arm lags it by a few mm): the approach slows
    // down as the command reaches the skin, so the cloth arrives slowly
    const ClosestResult cr = proximity.closestToArm(command_pose);
    if (cr.which >= 0) {
      Eigen::Vector3d to_arm = cr.result.distance > 1e-6 ? Eigen::Vector3d(cr.result.point_b - cr.result.point_a)
                                                         : Eigen::Vector3d(-cr.result.normal);
      const double gap = std::max(0.0, cr.result.distance);
      const double speed = std::min(c.approach_step_m / task_step_s, c.approach_gain_1_s * gap + c.approach_touch_m_s);
      if (to_arm.norm() > 1e-9) offset += speed * period * to_arm.normalized();
    }
  }
  if (offset.norm() > c.max_offset_m) offset *= c.max_offset_m / offset.norm();
}

void LimitTouchSpeed(const ComplianceSettings& c, PersonProximity& proximity, const Eigen::Isometry3d& command_pose,
                     const Eigen::Vector3d& previous, double period, Eigen::Vector3d& p_cmd, Eigen::Vector3d& offset) {
  if (!c.limit_touch_speed || !(c.retreat || c.approach)) return;
  const ClosestResult cr = proximity.closestToArm(command_pose);
  if (cr.which < 0 || cr.result.distance >= c.touch_band_m) return;
  const Eigen::Vector3d to_arm = -cr.result.normal;  // normal points from the arm to the cloth
  const double allowed = (c.approach_gain_1_s * std::max(0.0, cr.result.distance) + c.approach_touch_m_s) * period;
  const double toward = (p_cmd - previous).dot(to_arm);
  if (toward > allowed) {
    offset -= (toward - allowed) * to_arm;
    p_cmd -= (toward - allowed) * to_arm;
  }
}

}  // namespace tb
