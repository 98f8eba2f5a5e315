#include "engine/workflows/bed_bathing/reward.h"

namespace tb {

BedBathingRewardTerms BedBathingReward(const BedBathingRewardInputs& in, const BedBathingRewardWeights& w) {
  BedBathingRewardTerms t;
  t.distance = w.distance * -in.tool_person_distance_m;
  t.action = w.action * -in.action_norm;
  t.wiping = w.wiping * double(in.new_markers);
  t.velocity = w.velocity * -in.tool_speed_m_s;
  t.force_nontarget = w.force_nontarget * -(in.total_force_on_person_N - in.tool_force_on_person_N);
  t.high_forces =
      w.high_forces * (in.tool_force_on_person_N < w.high_force_threshold_N ? 0.0 : -in.tool_force_on_person_N);
  t.total = t.distance + t.action + t.wiping + t.velocity + t.force_nontarget + t.high_forces;
  return t;
}

}  // namespace tb
