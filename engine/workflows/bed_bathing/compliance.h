// Force compliance of the wipe (RL for Robotic Assisted Tasks, n.d., §4.3 and §5.3): when the
// force on the person exceeds the limit, the cloth's command moves away along
// the normal of the highest-force contact; with no contact at all, it moves
// towards the closest point of the washed arm. Both act on the running DMP
// through its coupling term (an output offset), decided from the last control
// period's measurements.
#pragma once

#include <Eigen/Geometry>

#include "engine/workflows/bed_bathing/proximity.h"

namespace tb {

// All editable (the DMP panel, sessions, scripts).
struct ComplianceSettings {
  bool retreat = true;           // force above the limit -> move away along the contact normal
  bool approach = true;          // no contact at all -> move towards the closest arm part
  double force_limit_N = 10.0;   // on the person, tool + robot
  double retreat_step_m = 0.005;   // per task step (0.1 s)
  double approach_step_m = 0.01;   // per task step
  // The approach slows down near the skin so touching it does not hit it:
  // speed = min(approach_step / task_step, gain * gap + touch speed), gap the
  // FCL distance cloth -> arm (without it a rigid arm sees a 50 N impact).
  double approach_gain_1_s = 5.0;
  double approach_touch_m_s = 0.01;
  // The same speed limit applied to the DMP's own path: the command never moves
  // towards the arm faster than gain * gap + touch speed (the excess goes into
  // the offset), so a path dipping into the arm or dropping onto the forearm at
  // the elbow lands softly instead of as an impact on a rigid limb.
  bool limit_touch_speed = true;
  double touch_band_m = 0.02;  // limit applies when the gap is below this
  double max_offset_m = 0.12;      // |accumulated offset| cap
};

// What the last control period measured on the person.
struct ComplianceMeasurement {
  double force_N = 0;      // mean total force person <-> robot
  bool contact = false;    // any contact
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // of the highest-force contact, out of the person
};

// One control period of `period_s` (the thesis's moves are per task step of
// `task_step_s` and spread over its control steps) on `offset`: retreat, or
// approach when there is no contact and the cloth is not lifted over a zone
// (`lifted`). `command_pose`: the last commanded cloth pose. Then caps |offset|.
void UpdateComplianceOffset(const ComplianceSettings& settings, const ComplianceMeasurement& measured, bool lifted,
                            double period_s, double task_step_s, PersonProximity& proximity,
                            const Eigen::Isometry3d& command_pose, Eigen::Vector3d& offset);

// The touch-speed limit on the new command `p_cmd` (moved from `previous` in
// one period): near the arm it may approach no faster than
// gain * gap + touch speed; the excess is taken off `p_cmd` and `offset`.
void LimitTouchSpeed(const ComplianceSettings& settings, PersonProximity& proximity,
                     const Eigen::Isometry3d& command_pose, const Eigen::Vector3d& previous, double period_s,
                     Eigen::Vector3d& p_cmd, Eigen::Vector3d& offset);

}  // namespace tb
