// The project's own bed-bathing wipe demonstration and the thesis's four
// start/goal pairs (RL for Robotic Assisted Tasks, n.d., §4.4, §5.2.1), generated from a PersonBody: the
// washcloth centre slides over the skin of the right arm from the shoulder to
// the wrist (descending) and back (ascending), the cloth's +z pointing into the
// arm and its +x along the arm. assets/demos/ holds the files this writes.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion/trajectory.h"
#include "engine/scene/person.h"

namespace tb {

class JsonValue;

// Format version of the pairs file (bed_bathing_wipe_pairs.json).
inline constexpr int kWipePairsVersion = 1;

struct WipeDemoOptions {
  double sample_dt_s = 0.02;          // demonstration sample period
  double descending_duration_s = 2.4;  // ~17 cm/s mean, like the thesis's net (Table 4)
  double ascending_duration_s = 1.8;   // ~22 cm/s mean
  // Path along the arm axis (arc length u, m from the shoulder landmark).
  double start_offset_m = 0.09;  // clear of the oversized shoulder sphere (thesis §5.2.1)
  double end_offset_m = 0.045;   // cloth edge at the wrist
  double press_depth_m = 0.001;  // cloth bottom below the skin: a light contact (~3-5 N on the PD servo)
  // The thesis's demo curves towards the torso after making contact (§4.4):
  // the descending path turns this far towards the torso at mid upper arm.
  double torso_curve_deg = 10.0;
  // Second pair: rotated about the arm axis towards the outer side (+y side of
  // the straight arm), "shortly displaced around the arm" (§5.2.1). 12 deg:
  // at 35 deg the arm links reach round the limb and press on it (90-180 N).
  double second_pair_deg = 12.0;
  double cloth_half_thickness_m = 0.0025;  // tool_cloth box 0.09 x 0.04 x 0.005
  double cloth_half_length_m = 0.045;
};

// Capsule axes of the right arm (from the PersonBody parts), m, world.
struct ArmAxis {
  Eigen::Vector3d upper_a, upper_b, fore_a, fore_b;
  double upper_radius = 0, fore_radius = 0;
  double upperLength() const { return (upper_b - upper_a).norm(); }
  double foreLength() const { return (fore_b - fore_a).norm(); }
  double length() const { return upperLength() + foreLength(); }
};
ArmAxis RightArmAxis(const PersonBody& person);

// Cloth-centre pose (7-vector x, y, z, qw, qx, qy, qz) at arc length u along the
// arm, rotated phi rad about the arm axis from the top (phi > 0 towards the
// outer side), pressed press_m into the skin.
Eigen::VectorXd WipePose(const PersonBody& person, double u, double phi, double press_m,
                         const WipeDemoOptions& options = {});

// Times (s, demo clock) of one demonstrated stroke; t_elbow is where the cloth
// passes the elbow (the flexed-arm split).
struct WipeStroke {
  double t0 = 0, t_elbow = 0, t1 = 0;
};

struct WipeDemo {
  Trajectory trajectory;  // t, x, y, z, qw, qx, qy, qz (world)
  WipeStroke descending, ascending;
};

// The demonstration for `person` (the bundled one uses the straight-arm scene).
WipeDemo GenerateWipeDemo(const PersonBody& person, const WipeDemoOptions& options = {});

// One DMP of a motion: which part of the demonstration it is learned from
// (stroke "descending"/"ascending", part "full"/"upper_arm"/"forearm") and its
// new start and goal poses (7-vectors).
struct WipeSegmentSpec {
  std::string stroke;
  std::string part = "full";
  Eigen::VectorXd start, goal;
};
struct WipeMotionSpec {
  std::string name;  // "descending 1", "ascending 1", "descending 2", "ascending 2"
  std::vector<WipeSegmentSpec> segments;
};

// The four motions: pair 1 on top of the arm, pair 2 rotated second_pair_deg
// about it. flexed: each motion split at the elbow (two DMPs).
std::vector<WipeMotionSpec> MakeWipeMotions(const PersonBody& person, bool flexed,
                                            const WipeDemoOptions& options = {});

// The pairs file: demo stroke times plus the motions for both arm poses.
struct WipePairsFile {
  WipeStroke descending, ascending;
  std::vector<WipeMotionSpec> straight, flexed;
};
WipePairsFile MakeWipePairs(const PersonBody& straight, const PersonBody& flexed,
                            const WipeDemo& demo, const WipeDemoOptions& options = {});
std::string WipePairsToJson(const WipePairsFile& file);
// Throws UserError "SOURCE: KEY: what to fix".
WipePairsFile WipePairsFromJson(const std::string& text, const std::string& source);
WipePairsFile LoadWipePairs(const std::string& path);
// One list of motions as JSON text ([{"name", "segments": [{"stroke", "part",
// "start", "goal"}]}]) and back (from a value of a file being read, whose key
// path prefixes error messages: "motions[0].segments[1].start").
std::string WipeMotionsToJson(const std::vector<WipeMotionSpec>& motions);
std::vector<WipeMotionSpec> WipeMotionsFromJson(const JsonValue& motions);

// The samples of `demo` with t in [t_from, t_to] (within 1e-9 s), times rebased to 0.
Trajectory SliceTrajectory(const Trajectory& demo, double t_from, double t_to);
// The demo samples one segment is learned from.
Trajectory SegmentDemo(const WipeDemo& demo, const WipeSegmentSpec& segment);

// Column names of the demo CSV: t, x, y, z, qw, qx, qy, qz.
std::vector<std::string> WipeDemoColumns();
// Writes the CSV and the pairs JSON for the bundled scenes into `dir`
// (bed_bathing_wipe.csv, bed_bathing_wipe_pairs.json); returns their paths.
std::vector<std::string> WriteBundledWipeDemo(const std::string& dir, const WipeDemoOptions& options = {});
// Loads a demo CSV (t, x, y, z, qw, qx, qy, qz) plus stroke times from a pairs file.
WipeDemo LoadWipeDemo(const std::string& csv_path, const WipePairsFile& pairs);
// A demonstration recorded by dragging the tool (a LinkPathRecorder path, at
// least 10 samples) split into its two strokes: out to the sample farthest
// from the start and back, each split at the sample nearest the person's
// elbow (in the bed plane). Throws UserError for a path too short to split.
WipeDemo SplitRecordedWipe(const Trajectory& path, const PersonBody& person);
// assets/demos/bed_bathing_wipe.csv and ..._pairs.json.
std::string BundledWipeDemoPath();
std::string BundledWipePairsPath();

}  // namespace tb
