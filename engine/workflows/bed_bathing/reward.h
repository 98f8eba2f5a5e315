// The BedBathing reward of Assistive Gym (its config.ini weights) that the
// thesis's Tables 4-6 report, evaluated once per 0.1 s task step:
//   r  = 1.0 * (-closest distance tool->person) + 0.01 * (-|action|) + 5.0 * (markers newly wiped)
//   hp = 0.25 * (-tool speed) + 0.01 * (-(total force on person - tool force on person))
//        + 0.05 * (0 if tool force < 10 N else -tool force)
// reward = r + hp (human-preference coefficients C_v, C_f, C_hf all 1).
#pragma once

namespace tb {

struct BedBathingRewardWeights {
  double distance = 1.0;
  double action = 0.01;
  double wiping = 5.0;
  double velocity = 0.25;
  double force_nontarget = 0.01;
  double high_forces = 0.05;
  double high_force_threshold_N = 10.0;
};

struct BedBathingRewardInputs {
  // Signed closest distance tool -> person (m; negative when penetrating, as
  // PyBullet's getClosestPoints reports it).
  double tool_person_distance_m = 0;
  // |action|: Assistive Gym's action is the per-step joint change / 0.05 rad,
  // clipped to [-1, 1] per joint; its Euclidean norm.
  double action_norm = 0;
  int new_markers = 0;               // wiped during this step
  double tool_speed_m_s = 0;         // end-effector (cloth) speed
  double total_force_on_person_N = 0;  // tool + rest of the robot
  double tool_force_on_person_N = 0;
};

struct BedBathingRewardTerms {
  double distance = 0, action = 0, wiping = 0, velocity = 0, force_nontarget = 0, high_forces = 0;
  double total = 0;
};

BedBathingRewardTerms BedBathingReward(const BedBathingRewardInputs& in,
                                       const BedBathingRewardWeights& w = BedBathingRewardWeights());

}  // namespace tb
