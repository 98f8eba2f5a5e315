// Pacing of the simulation against the wall clock (like MuJoCo simulate's
// StepControl): run/pause, single-step requests, a speed factor and the
// measured real-time factor. Pure logic: the caller passes the wall time of
// each frame, so it never reads a clock and tests are exact.
#pragma once

#include <array>
#include <cstdint>

namespace tb {

enum class PaceStatus { kOk, kPaused, kDiverged };

// What to do this frame: run `steps` physics steps (0..max per frame).
struct StepPlan {
  int steps = 0;
  PaceStatus status = PaceStatus::kOk;
  bool capped = false;  // wanted more steps than the cap; the backlog was dropped
};

class StepControl {
 public:
  static constexpr double kMinSpeed = 0.1;
  static constexpr double kMaxSpeed = 4.0;

  // timestep: s per physics step; max_steps_per_frame caps a frame so a slow
  // machine falls behind real time instead of spiralling; window_s is the
  // wall time the real-time factor averages over.
  explicit StepControl(double timestep = 0.001, int max_steps_per_frame = 200, double window_s = 1.0);

  void run();
  void pause();
  void togglePause();
  bool paused() const { return paused_; }
  // While paused, the next advance() plans exactly one step.
  void requestSingleStep();
  // Clamped to [kMinSpeed, kMaxSpeed]; non-finite values are ignored.
  void setSpeedFactor(double factor);
  double speedFactor() const { return speed_; }
  // The world diverged: plans no steps until reset().
  void markDiverged();
  bool diverged() const { return diverged_; }
  // Clears divergence, the time backlog and the measurement (keeps pause/speed).
  void reset();

  // Plans the steps for a frame that took wall_dt seconds (negative or
  // non-finite counts as 0). The plan is assumed executed.
  StepPlan advance(double wall_dt);

  // Simulated seconds per wall second over the last window (0 before any
  // wall time has passed). Equals speedFactor() when keeping up.
  double realTimeFactor() const;
  uint64_t totalSteps() const { return total_steps_; }

 private:
  struct Sample {
    double wall = 0.0;
    double sim = 0.0;
  };
  void record(double wall, double sim);

  double dt_;
  int max_steps_;
  double window_;
  bool paused_ = false;
  bool single_step_ = false;
  bool diverged_ = false;
  double speed_ = 1.0;
  double backlog_ = 0.0;  // simulated seconds owed to the wall clock
  uint64_t total_steps_ = 0;

  static constexpr int kSamples = 512;  // frames kept for the window
  std::array<Sample, kSamples> samples_{};
  int head_ = 0, count_ = 0;
};

}  // namespace tb
