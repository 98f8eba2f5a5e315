// Synthetic NAO reference motions, the training data of the NAO VAE whose
// decoder is psi_r (TeachMe, n.d., §III-C: "from the four reference motion patterns
// on both arms, we created 20k frames by noise addition data augmentation" for
// hand waving, two patterns and 10k frames for saluting). The paper made them
// in Choregraphe; here they are joint patterns with randomised parameters.
//
// The patterns must span the poses teachers give, or phase 3 cannot reach
// them through psi_r: every pattern's parameters are drawn from ranges that
// cover the generator's teacher poses (engine/skeleton/generator.cc), and the
// moving arm's wrist yaw is drawn over a wide range (-0.5 .. 1.6 rad) because
// a reference animator does not know which palm orientation a person will
// choose. That wrist yaw is what L_p2 cannot see and phase 3 teaches.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/skeleton/nao_arm.h"

namespace tb {

// The six patterns: four for hand waving, two for saluting.
enum class NaoReferencePattern {
  kWaveRight,      // right hand waves, left arm at rest
  kWaveLeft,       // left hand waves
  kWaveBoth,       // both hands wave
  kWaveRightHigh,  // right hand waves with the upper arm raised forward
  kSaluteRight,    // right hand at the forehead, palm turned down
  kSaluteForward,  // the same with the elbow further forward
};
inline constexpr int kNaoReferencePatternCount = 6;
const char* NaoReferencePatternName(NaoReferencePattern pattern);  // "wave_right", ...

struct NaoReferenceOptions {
  int waving_frames = 20000;  // the paper's
  int saluting_frames = 10000;
  int frames_per_repetition = 40;  // frames drawn from one draw of a pattern's parameters
  double noise_rad = 0.03;         // per-joint Gaussian noise of every frame (the augmentation)
  double ramp_fraction = 0.2;      // share of frames on the way between rest and the motion
  std::uint64_t seed = 1;
};

struct NaoReferenceSet {
  Eigen::MatrixXd poses;  // frames x 10, TeachMe joint order, rad, inside the limits
  std::vector<NaoReferencePattern> pattern;  // per frame
  std::vector<int> waving_rows, saluting_rows;  // row indices per class
};

// Deterministic in the options (own draws on std::mt19937_64). Joints are kept
// 0.01 rad inside `nao`'s limits. Throws UserError "OPTION: ..." for counts
// below 1 or a negative noise.
NaoReferenceSet GenerateNaoReferenceMotions(const NaoArmKinematics& nao, const NaoReferenceOptions& options);

}  // namespace tb
