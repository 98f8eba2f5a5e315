// The AMI workflow's multi-joint loop (Multi-Joint AMI, n.d., Figs. 1-2) as a Task, driver
// "ami_multijoint": the robot of the scene's workflow block plays a reference
// made by the GRU generator (gru_generator.h), one sample every 22 ms to the
// PD servo of each of the generator's joints, cycle after cycle, while the
// person's recorded samples arrive at the same rate:
//
//   person sample -> SODTW column against the reference cycle (sodtw.h,
//   kappa from the reference's ranges) -> when the person's cycle ends, its
//   cost D_o -> fuzzy engine (fuzzy.h; inputs the cost relative to the class
//   average and the person's range over the reference's) -> amplitude and
//   frequency factors -> the GRU inputs times those factors -> a new reference
//   -> played from the next reference cycle on (the robot finishes its cycle).
//
// Instructor logic ("lower cost raises the difficulty step by step"): the
// factors compound, one step per `patience` complete person cycles: a low
// cost makes the motion larger and slower (harder, Table II), a high one
// smaller and faster; the compounded factors stay within [amplitude_min,
// amplitude_max] x [frequency_min, frequency_max] of the start, and every
// command within the joints' URDF limits.
//
// The start reference: the GRU on the inputs of the `default` motion (CSV;
// "" = the generated normal-speed fist bump, fist_bump.h). The person: a CSV
// with the generator's joint columns (a generated subject, `ami fist-bump`) or
// an NTU .skeleton clip retargeted onto the arm (arm_retarget.h). The task
// ends when the person's samples run out.
//
// Streams: "ami_multijoint" sampled (per joint command and actual, the open
// segment's cost, the compounded factors), event streams "ami_segments" (every
// complete person cycle: its cost, the fuzzy inputs and outputs) and
// "ami_references" (every new reference), a marker per new reference.
//
//   "driver": {"type": "ami_multijoint", "model": "../ami/models/fist_bump", "person": "p.csv",
//              "default": "", "rules": "", "class_average": 0, "patience": 1,
//              "amplitude_min": 0.5, "amplitude_max": 1.6, "frequency_min": 0.5, "frequency_max": 1.6}
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/task.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/gru_generator.h"

namespace tb {

class SodtwTracker;

struct AmiMultiJointConfig {
  std::string model;         // GRU generator stem (MODEL.pt/.json/.generator.json)
  std::string person_path;   // CSV or .skeleton
  std::string default_path;  // "" = the generated normal-speed fist bump
  std::string rules_path;    // "" = assets/ami/fuzzy_rules.json
  double class_average = 0.0;  // cost the rules' cost "scale" stands for; 0 = the generated normal subjects' against the first reference
  int patience = 1;            // complete person cycles per fuzzy step
  double amplitude_min = 0.5, amplitude_max = 1.6;  // of the compounded factors
  double frequency_min = 0.5, frequency_max = 1.6;
  std::string person_arm;        // .skeleton: right | left | "" = the robot arm's side
  double skeleton_trim_s = 0.0;  // .skeleton: seconds dropped at each end
};

void ValidateAmiMultiJointConfig(const AmiMultiJointConfig& config, const std::string& file,
                                 const std::function<std::string(const std::string& key)>& place);
std::string AmiMultiJointDriverJson(const AmiMultiJointConfig& config);

// One complete person cycle as the loop saw it.
struct AmiSegmentStep {
  double t = 0.0;  // s, when it closed
  int start = 0, length = 0;
  double cost = 0.0;        // D_o (rad summed over the DTW path, kappa-weighted)
  double fuzzy_cost = 0.0;  // the cost as the rules read it (cost x scale / class average)
  double range_ratio = 1.0;  // the person's range over the reference's (largest-kappa joint)
  double amplitude = 1.0, frequency = 1.0;  // the fuzzy engine's factors (1 between steps)
  double amplitude_total = 1.0, frequency_total = 1.0;  // compounded, after it
  bool stepped = false;     // the factors changed the reference
};

class AmiMultiJointTask : public Task {
 public:
  // Loads the model, the rules and the inputs now (bad files fail before a run).
  explicit AmiMultiJointTask(AmiMultiJointConfig config, std::string source = "");
  ~AmiMultiJointTask() override;

  void attach(Simulation& sim) override;
  void declareStreams(SimRecorder& recorder) override;
  void control(Simulation& sim, double t) override;
  void observe(const Simulation& sim) override;
  double duration() const override;
  bool endsByItself() const override { return true; }
  bool finished() const override { return finished_; }
  std::string summaryJson() const override;
  void orphan() override;

  // State for the panel (after attach(); the simulation's thread).
  const AmiMultiJointConfig& config() const { return config_; }
  const std::vector<std::string>& joints() const { return joints_; }
  const Eigen::VectorXd& kappa() const { return kappa_; }
  const std::vector<AmiSegmentStep>& segments() const { return segments_; }
  double openCost() const;
  double amplitudeTotal() const { return amp_total_; }
  double frequencyTotal() const { return freq_total_; }
  const Eigen::MatrixXd& person() const { return person_; }          // samples x J
  const Eigen::MatrixXd& firstReference() const { return first_ref_; }  // one cycle x J
  const Eigen::MatrixXd& previousReference() const { return prev_ref_; }
  const Eigen::MatrixXd& reference() const { return ref_; }            // the cycle being played
  int references() const { return references_; }
  int samplesSent() const { return samples_; }
  const FuzzyEngine& fuzzy() const { return fuzzy_; }
  // Replace the rules (the panel's editor); used from the next segment on.
  void setRules(const FuzzyEngine& rules) { fuzzy_ = rules; }
  double classAverage() const { return class_average_; }

 private:
  Eigen::MatrixXd makeReference(const Eigen::VectorXd& inputs) const;  // one cycle, within limits
  void closeSegment(double t);

  AmiMultiJointConfig config_;
  std::string source_;
  std::unique_ptr<AmiGruGenerator> gru_;
  FuzzyEngine fuzzy_;
  std::vector<std::string> joints_;
  Eigen::MatrixXd person_, default_;  // samples x J
  bool person_is_skeleton_ = false;
  Eigen::VectorXd kappa_, inputs0_, inputs_;
  double class_average_ = 1.0, ref_range_ = 1.0;
  int range_joint_ = 0;
  // robot
  int robot_ = -1, world_index_ = -1;
  std::vector<int> dofs_;
  Eigen::VectorXd lower_, upper_, target_, zero_qd_, command_, actual_;
  // the loop
  std::unique_ptr<SodtwTracker> tracker_;
  Eigen::MatrixXd first_ref_, prev_ref_, ref_, pending_ref_;
  bool have_pending_ = false;
  int ref_index_ = 0, references_ = 0;
  long sample_ = -1;
  int samples_ = 0, person_i_ = 0, since_step_ = 0;
  double amp_total_ = 1.0, freq_total_ = 1.0;
  std::vector<AmiSegmentStep> segments_;
  bool finished_ = false, orphaned_ = false;
  double err_sq_ = 0.0;
  long err_n_ = 0;
  SimRecorder* recorder_ = nullptr;
  int segments_stream_ = -1, references_stream_ = -1;
};

void RegisterAmiMultiJointDriver();
std::unique_ptr<Task> MakeAmiMultiJointDriver(const ScriptBlock& block);

// `teachbench ami multijoint`: a built-in script over the driver.
struct AmiMultiJointRunOptions : AmiMultiJointConfig {
  std::string scene = "zeno_ami";
  double seconds = 0.0;  // 0 = until the person's samples run out
  std::string recording_dir;
  bool overwrite_recording = false;
};
ReplayScript AmiMultiJointRunScript(const AmiMultiJointRunOptions& options);
struct AmiMultiJointRunResult {
  std::string summary_json;  // the task's summaryJson()
  RunOutcome status;
  std::string dir;
};
AmiMultiJointRunResult RunAmiMultiJoint(const AmiMultiJointRunOptions& options);

}  // namespace tb
