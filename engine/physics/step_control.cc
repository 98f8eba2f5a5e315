#include "engine/physics/step_control.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tb {

StepControl::StepControl(double timestep, int max_steps_per_frame, double window_s)
    : dt_(timestep), max_steps_(std::max(1, max_steps_per_frame)), window_(window_s) {
  if (!(timestep > 0.0)) throw std::invalid_argument("StepControl: timestep must be > 0");
  if (!(window_s > 0.0)) throw std::invalid_argument("StepControl: window must be > 0");
}

void StepControl::run() { paused_ = false; }
void StepControl::pause() { paused_ = true; }
void StepControl::togglePause() { paused_ = !paused_; }
void StepControl::requestSingleStep() { single_step_ = true; }

void StepControl::setSpeedFactor(double factor) {
  if (!std::isfinite(factor)) return;
  speed_ = std::clamp(factor, kMinSpeed, kMaxSpeed);
}

void StepControl::markDiverged() { diverged_ = true; }

void StepControl::reset() {
  diverged_ = false;
  single_step_ = false;
  backlog_ = 0.0;
  head_ = count_ = 0;
}

StepPlan StepControl::advance(double wall_dt) {
  if (!std::isfinite(wall_dt) || wall_dt < 0.0) wall_dt = 0.0;
  StepPlan plan;
  if (diverged_) {
    plan.status = PaceStatus::kDiverged;
    single_step_ = false;
    backlog_ = 0.0;
    record(wall_dt, 0.0);
    return plan;
  }
  if (paused_) {
    plan.status = PaceStatus::kPaused;
    plan.steps = single_step_ ? 1 : 0;
    single_step_ = false;
    backlog_ = 0.0;  // resuming must not replay the paused time
    total_steps_ += plan.steps;
    record(wall_dt, plan.steps * dt_);
    return plan;
  }
  single_step_ = false;
  backlog_ += wall_dt * speed_;
  // a tiny epsilon so 1 ms of wall time at 1x is exactly one 1 ms step
  const double wanted = std::floor(backlog_ / dt_ + 1e-9);
  int steps = static_cast<int>(std::min(wanted, static_cast<double>(max_steps_)));
  if (wanted > max_steps_) {
    plan.capped = true;
    backlog_ = 0.0;  // drop what cannot be caught up
  } else {
    backlog_ = std::max(0.0, backlog_ - steps * dt_);
  }
  plan.steps = steps;
  total_steps_ += steps;
  record(wall_dt, steps * dt_);
  return plan;
}

void StepControl::record(double wall, double sim) {
  samples_[head_] = Sample{wall, sim};
  head_ = (head_ + 1) % kSamples;
  count_ = std::min(count_ + 1, kSamples);
}

double StepControl::realTimeFactor() const {
  // newest frames first until the window is filled
  double wall = 0.0, sim = 0.0;
  for (int i = 0; i < count_ && wall < window_; ++i) {
    const Sample& s = samples_[(head_ - 1 - i + kSamples) % kSamples];
    wall += s.wall;
    sim += s.sim;
  }
  return wall > 0.0 ? sim / wall : 0.0;
}

}  // namespace tb
