#include "engine/workflows/bed_bathing/metrics.h"

#include <algorithm>

namespace tb {

void MotionMetricsAccumulator::begin(MotionMetrics* metrics) {
  m_ = metrics;
  force_sum_ = speed_sum_ = 0;
}

void MotionMetricsAccumulator::addSample(double force, bool contact, double speed, double period, double wiped) {
  MotionMetrics& mm = *m_;
  mm.samples += 1;
  speed_sum_ += speed;
  mm.mean_speed_cm_s = 100.0 * speed_sum_ / mm.samples;
  if (contact) {
    mm.contact_samples += 1;
    force_sum_ += force;
    mm.mean_force_N = force_sum_ / mm.contact_samples;
  }
  mm.max_force_N = std::max(mm.max_force_N, force);
  mm.duration_s += period;
  mm.wiped_percent = wiped;
}

void MotionMetricsAccumulator::addTaskStep(double reward, double cumulative) {
  m_->reward += reward;
  m_->cumulative_reward = cumulative;
  m_->task_steps += 1;
}

void MotionMetricsAccumulator::addZoneForce(double force) {
  if (m_) m_->zone_max_force_N = std::max(m_->zone_max_force_N, force);
}

}  // namespace tb
