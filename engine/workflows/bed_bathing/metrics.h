// The thesis's per-motion features (RL for Robotic Assisted Tasks, n.d., Tables 4-6), kept up
// to date while a motion runs. Force samples are the mean of the
// per-physics-step total normal force person <-> robot (tool included) over
// each control step; a contact sample is one with any contact.
#pragma once

#include <string>

namespace tb {

struct MotionMetrics {
  std::string name;
  double mean_force_N = 0;      // over contact samples
  double max_force_N = 0;       // largest sample
  double mean_speed_cm_s = 0;   // measured cloth speed, over all control steps of the motion
  double reward = 0;            // sum over the motion's task steps
  double cumulative_reward = 0;  // up to the end of this motion
  double wiped_percent = 0;     // markers wiped so far (cumulative), % of all
  double zone_max_force_N = 0;  // largest per-physics-step force of contacts inside avoid zones
  int samples = 0, contact_samples = 0, task_steps = 0;
  double duration_s = 0;
};

// Accumulates one motion's metrics from its control samples and task steps.
class MotionMetricsAccumulator {
 public:
  void begin(MotionMetrics* metrics);  // starts a motion (the metrics it writes)
  // One control period of `period_s` (s) that belonged to the motion.
  void addSample(double force_N, bool contact, double speed_m_s, double period_s, double wiped_percent);
  // One task step's reward, and the run's cumulative reward after it.
  void addTaskStep(double reward, double cumulative_reward);
  // A physics step's force of contacts inside avoid zones.
  void addZoneForce(double force_N);

 private:
  MotionMetrics* m_ = nullptr;
  double force_sum_ = 0, speed_sum_ = 0;
};

}  // namespace tb
