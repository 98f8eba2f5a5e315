// Generated people for adaptive motion imitation (the real subjects' data of
// Taghavi et al., n.d., cannot be had): a Zeno-type arm's default hammering motion and 24
// subjects imitating it, 11 slow, 6 fast and 7 carrying a weight, each with
// measurement noise, tremor and a reaction lag. Seeded and deterministic on
// every platform (own uniform and normal draws over std::mt19937_64).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "engine/motion/fourier.h"
#include "engine/workflows/ami/joint_recording.h"

namespace tb {

// Columns of the recordings: Zeno's four arm joints (assets/robots/zeno).
// The hammering is done with the elbow flexion elbow_gamma, the paper's
// joint 3 ("due to the range of motion, we selected the elbow joint data").
extern const std::vector<std::string> kZenoArmJoints;
extern const char* const kHammerJoint;
constexpr int kHammerSamples = 171;        // Taghavi et al., n.d.: 3 default cycles = 171 samples
constexpr double kDefaultSpeedFactor = 0.11;  // rad/sample; shape factor 1

// The default hammering motion, all joints at w = 0.11 rad/sample, 171
// samples. The elbow's peak speed stays under Zeno's 3 rad/s limit.
FourierMotion DefaultHammering();

struct SubjectSpec {
  std::string id;     // "slow_01" .. "slow_11", "fast_01" .., "weighted_01" ..
  std::string group;  // slow | fast | weighted
  int number = 0;     // 1-based within the group: the paper's subject number
  double alpha = 1.0, w = kDefaultSpeedFactor;           // shape and speed at the start
  double alpha_end = 1.0, w_end = kDefaultSpeedFactor;   // at the end (drift: weighted only)
  double noise_rad = 0.0;    // measurement noise (Kinect), standard deviation
  double tremor_rad = 0.0;   // tremor amplitude
  double tremor_hz = 0.0;
  int lag_samples = 0;       // reaction lag: the person holds the start pose this long
  unsigned long long seed = 0;
  // The paper's % DTW decrease for this subject (Tables 3-4), NaN if none.
  double paper_decrease_percent = std::numeric_limits<double>::quiet_NaN();
  std::string paper_note;    // published factors used, e.g. "Fig. 3: alpha 1.1, w 0.31"
};

// The 24 subjects. Factors are drawn in the ranges (slow w 0.05-0.08,
// fast 0.25-0.33; weighted start near the default and drift slower and
// smaller, as Fig. 8 shows for most); where Taghavi et al., n.d., publishes a subject's
// factors they are used: fast S1 alpha 1.1, w 0.31 (Fig. 3), slow S2 w 0.06
// (Fig. 5).
std::vector<SubjectSpec> GeneratedSubjectSpecs(unsigned long long seed = 1);

// One subject imitating `default_motion` for `samples` samples of 22 ms:
// phase theta(i+1) = theta(i) + w(i) and shape alpha(i) drift linearly from
// start to end values, each with a slow 3 % wander; the person holds the
// start pose for lag_samples, then phi_j(i) = a0_j + alpha g_j(theta(i - lag))
// plus tremor and noise (g_j: joint j's harmonic bracket of eq. (2)).
JointRecording GenerateSubject(const FourierMotion& default_motion, const SubjectSpec& spec,
                               int samples = kHammerSamples);

// Writes default_hammering.csv, default_hammering.json, one CSV per subject
// and subjects.json (a versioned manifest: every spec and its file) into dir
// (created). Returns the files written.
std::vector<std::string> WriteGeneratedSubjects(const std::string& dir, unsigned long long seed = 1);

// The manifest written above: {"format": "teachbench-ami-subjects", "version": 1, ...}.
constexpr int kSubjectManifestVersion = 1;
struct SubjectManifest {
  unsigned long long seed = 0;
  std::string default_file;  // relative to the manifest's folder
  std::vector<SubjectSpec> subjects;
  std::vector<std::string> files;  // per subject, relative
};
SubjectManifest LoadSubjectManifest(const std::string& path);
// The manifest's text; UserError "SOURCE: KEY: what" for a broken one.
SubjectManifest SubjectManifestFromJson(const std::string& text, const std::string& source);

}  // namespace tb
