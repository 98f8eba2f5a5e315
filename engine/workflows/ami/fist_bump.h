// Generated fist-bump data for the multi-joint AMI paper (Multi-Joint AMI, n.d., §IV; its 15
// Kinect subjects cannot be had): a Zeno-type 4-DOF arm's fist bump (shoulder
// alpha, beta; elbow theta, gamma) demonstrated at slow, normal and fast speed,
// 15 subjects imitating it, and the resampled slower / faster / lower / higher
// range versions of Multi-Joint AMI, n.d., Fig. 7. Subjects 1-10 train the GRU, 11-15 test
// it. Seeded and deterministic on every platform (AmiDraws).
//
// Why the generated costs order fast < normal < slow (Multi-Joint AMI, n.d., Table II): a
// person imitating a slow demonstration does not hold the slow pace (they drift
// faster and unevenly) nor the amplitude, and a slow cycle has more samples to
// add up; a fast one is short and is followed closely. The per-mode imitation
// errors below are our model of that, not measured data.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/fourier.h"
#include "engine/workflows/ami/joint_recording.h"

namespace tb {

enum class FistBumpSpeed { kSlow = 0, kNormal = 1, kFast = 2 };
const char* FistBumpSpeedName(FistBumpSpeed speed);  // "slow" | "normal" | "fast"
// Throws UserError "PLACE: expected slow, normal or fast" for anything else.
FistBumpSpeed ParseFistBumpSpeed(const std::string& name, const std::string& place);

constexpr int kFistBumpSubjects = 15;
constexpr int kFistBumpTrainSubjects = 10;  // 1..10 train, 11..15 test
constexpr int kFistBumpCycle = 60;          // samples per normal-speed cycle (Multi-Joint AMI, n.d.: 60)
constexpr int kFistBumpSamples = 180;       // 3 cycles of 60: the GRU's output length
constexpr int kFistBumpRecordingSamples = 300;  // long enough to resample 180 at 1.25x speed... and slower

// Samples per cycle of the robot's demonstration: slow 90, normal 60, fast 40 (22 ms each).
int FistBumpCycleSamples(FistBumpSpeed speed);

// The robot's fist bump at a speed (w = 2 pi / cycle samples, all joints the
// same w): the shoulder alpha lifts the arm forward while the elbow gamma
// extends (the punch) and returns; beta and theta move a little. The ranges
// (rad) are Multi-Joint AMI, n.d., Table I's weights: alpha 0.80, beta 0.05, gamma 0.85,
// theta 0.13, so its range weights (RangeWeights, threshold 0.1) keep alpha and
// gamma, the paper's dominant joints. Within Zeno's URDF limits.
FourierMotion FistBumpReference(FistBumpSpeed speed, int samples = kFistBumpRecordingSamples);

// One subject's own traits and their imitation error per speed mode.
struct FistBumpSubject {
  int number = 0;           // 1..15
  bool train = true;        // 1..10
  double amplitude = 1.0;   // own scale of the motion
  Eigen::Vector4d offset = Eigen::Vector4d::Zero();  // own mean offset per joint (rad)
  double noise_rad = 0.0;   // Kinect noise, standard deviation
  double tremor_rad = 0.0, tremor_hz = 0.0;
  // per speed mode (slow, normal, fast): the person's speed over the robot's,
  // the speed and amplitude wander (relative standard deviations) and a phase lag (rad)
  double speed_ratio[3] = {1, 1, 1};
  double speed_wander[3] = {0, 0, 0};
  double amplitude_wander[3] = {0, 0, 0};
  double lag_rad[3] = {0, 0, 0};
  unsigned long long seed = 0;
};

// The 15 subjects (seed: generator seed).
std::vector<FistBumpSubject> FistBumpSubjects(unsigned long long seed = 1);

// `subject` imitating the robot's fist bump at `speed`, `samples` samples of
// 22 ms from the start of a cycle (the person's phase 0, as Multi-Joint AMI, n.d., segments
// its recordings). `amplitude_factor` and `frequency_factor` are a deliberate
// variation (a test subject asked to move with a larger range, slower, ..: seed
// 001 Figs. 9-13), 1 = imitate as well as they can. Columns kZenoArmJoints.
JointRecording GenerateFistBump(const FistBumpSubject& subject, FistBumpSpeed speed, double amplitude_factor = 1.0,
                                double frequency_factor = 1.0, int samples = kFistBumpRecordingSamples);

// Multi-Joint AMI, n.d., Fig. 7: a recording resampled (linear interpolation at i *
// frequency_factor: < 1 oversamples, slower; > 1 undersamples, faster) and
// scaled about each joint's mean by amplitude_factor (lower / higher range),
// `samples` samples long. Throws UserError when the recording is too short
// for the samples at that speed.
Eigen::MatrixXd ResampleMotion(const Eigen::Ref<const Eigen::MatrixXd>& motion, double frequency_factor,
                               double amplitude_factor, int samples);

// A named variation of Multi-Joint AMI, n.d., Table III (and the training grid's points).
struct MotionVariation {
  std::string name;  // "slower", "faster", "lower_range", "higher_range", "higher_range_slower", "normal"
  double amplitude = 1.0, frequency = 1.0;
};
// Table III's five rows: slower (frequency 0.8), faster (1.25), lower range
// (amplitude 0.8), higher range (1.2), higher range + slower (1.2, 0.8).
std::vector<MotionVariation> TableThreeVariations();
// The training set's resampling grid: frequency {0.8, 1, 1.25} x amplitude {0.8, 1, 1.2}.
std::vector<MotionVariation> TrainingVariations();

// Multi-Joint AMI, n.d., Table II on the generated subjects: each of the 15 subjects
// imitating the robot at each speed (180 samples), its multi-joint SODTW cost
// (MultiJointSodtw: abs local cost, kappa = RangeWeights(reference, 0.1), the
// mean over the complete person cycles) against that speed's reference.
struct FistBumpModeCost {
  FistBumpSpeed speed = FistBumpSpeed::kNormal;
  std::vector<double> costs;  // per subject 1..15
  double mean = 0.0, std = 0.0;  // population standard deviation
  double paper_mean = 0.0, paper_std = 0.0;  // Table II
};
std::vector<FistBumpModeCost> FistBumpTableTwo(unsigned long long seed = 1);
// kappa of the fist bump (RangeWeights of the normal reference, threshold 0.1).
Eigen::VectorXd FistBumpWeights();

}  // namespace tb
