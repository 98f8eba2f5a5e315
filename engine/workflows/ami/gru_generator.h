// The Multi-Joint AMI paper's GRU reference generator for the multi-joint AMI loop (its Fig. 3):
// a GruRegressor (engine/learning, 5 GRU + 5 dense layers) fed at every time
// step with the same input vector (multijoint.h: the two most significant
// Fourier amplitudes per joint, the fundamental frequency, the range of motion
// per joint) and giving the joint angles for 180 samples (3 cycles of 60 at the
// normal speed). Inputs and outputs are standardised with the training set's
// mean and standard deviation (Multi-Joint AMI, n.d.: "normalized to ensure uniform
// training across all ranges of motion"); the loss is eqs. (3)-(4) weighted by
// kappa_x (GruTrainer), Adam, mini-batches in a seeded order.
//
// Files: STEM.pt + STEM.json (the network, engine/learning/model_files.h:
// Python loads it with python/teachbench_models.py) and STEM.generator.json
//   {"format": "teachbench-ami-gru", "version": 1, "joints": [..], "phase_joint": 3,
//    "samples": 180, "input_mean": [..], "input_scale": [..], "output_mean": [..],
//    "output_scale": [..], "kappa": [..], "training": {"epochs", "loss": [..], ..}}
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/gru_regressor.h"
#include "engine/workflows/ami/draws.h"
#include "engine/workflows/ami/fist_bump.h"

namespace tb {

constexpr int kAmiGruFileVersion = 1;

// Sequences to train on (or test): raw input vectors and the target angles.
struct AmiGruDataset {
  std::vector<std::string> joints;  // output columns
  int phase_joint = 0;              // column giving the fundamental frequency
  Eigen::MatrixXd inputs;           // sequences x GruFeatureCount(J), raw (rad, rad/sample)
  std::vector<Eigen::MatrixXd> targets;  // each samples x J (rad)
  std::vector<std::string> labels;       // "s03 normal a1.20_f0.80"
  int size() const { return static_cast<int>(targets.size()); }
};

// The training set of Multi-Joint AMI, n.d., §IV: each listed subject (1-based; default the
// training subjects 1..10) at slow, normal and fast speed, each recording
// resampled over the grid TrainingVariations() (Fig. 7), 180 samples from a
// cycle start. Joints kZenoArmJoints; the phase joint elbow_gamma.
AmiGruDataset FistBumpTrainingSet(const std::vector<int>& subjects = {}, unsigned long long seed = 1);
// Parses "1-10" / "1,2,5" / "all" into subject numbers; UserError naming `place`.
std::vector<int> ParseSubjectList(const std::string& text, const std::string& place);

struct AmiGruTrainOptions {
  int epochs = 150;
  int batch = 32;           // sequences per Adam step
  double lr = 3e-3;
  // The learning rate per epoch: "cosine" (the default): from lr at the first
  // epoch down to lr x lr_final at the last along half a cosine period;
  // "constant": lr throughout; "step": lr,
  // x0.5 from 50 % of the epochs, x0.25 from 75 %, x lr_final from 90 %.
  // (150 epochs on subjects 1-10: cosine lowers every Table III RMSE, docs/ami.md.)
  std::string lr_schedule = "cosine";
  double lr_final = 0.02;
  double velocity_weight = 1.0;  // eq. (3)'s second term, as the paper
  // Standard deviation (standardised units) of the Gaussian noise added to
  // every input feature but w, drawn anew for each sequence of each batch
  // (AddGruInputNoise): training with input noise is a smoothness regulariser
  // (Bishop 1995). Without it the generator learns the ten training subjects'
  // own lags and offsets from their input vectors and carries them to other
  // subjects (Table III, docs/ami.md). w is left exact: the generated phase
  // follows it, so noise there blurs the frequency and the error grows cycle
  // by cycle. 0: none (the training of files without "input_noise").
  double input_noise = 0.3;
  unsigned long long seed = 1;
  int gru_layers = 5, gru_hidden = 32, dense_hidden = 32;  // 5 GRU + (4 hidden + 1 output) dense
};

class AmiGruGenerator {
 public:
  AmiGruGenerator(GruRegressor network, std::vector<std::string> joints, int phase_joint, Eigen::VectorXd input_mean,
                  Eigen::VectorXd input_scale, Eigen::VectorXd output_mean, Eigen::VectorXd output_scale,
                  Eigen::VectorXd kappa);

  // The joint angles (steps x J, rad) for a raw input vector.
  Eigen::MatrixXd generate(const Eigen::Ref<const Eigen::VectorXd>& features, int steps = kFistBumpSamples) const;
  // The input vector of a recording (samples x J), GruInputFeatures with this phase joint.
  Eigen::VectorXd features(const Eigen::Ref<const Eigen::MatrixXd>& motion, const std::string& source) const;

  const GruRegressor& network() const { return network_; }
  GruRegressor& network() { return network_; }
  const std::vector<std::string>& joints() const { return joints_; }
  int phaseJoint() const { return phase_joint_; }
  const Eigen::VectorXd& kappa() const { return kappa_; }
  const Eigen::VectorXd& inputMean() const { return input_mean_; }
  const Eigen::VectorXd& inputScale() const { return input_scale_; }
  const Eigen::VectorXd& outputMean() const { return output_mean_; }
  const Eigen::VectorXd& outputScale() const { return output_scale_; }

  // Training notes kept in the file ("training" object: epochs, loss curve, subjects, seed).
  std::vector<double> training_loss;
  std::vector<int> training_subjects;
  unsigned long long training_seed = 0;
  std::string training_lr_schedule;  // "cosine" | "step"; "" for a constant rate
  double training_input_noise = 0.0;  // AmiGruTrainOptions::input_noise

  void save(const std::string& stem) const;
  // Throws UserError "STEM.generator.json: KEY: what" (or the network files' errors).
  static AmiGruGenerator Load(const std::string& stem);

 private:
  GruRegressor network_;
  std::vector<std::string> joints_;
  int phase_joint_ = 0;
  Eigen::VectorXd input_mean_, input_scale_, output_mean_, output_scale_, kappa_;
};

// What STEM.generator.json holds (the network aside). UserError "SOURCE: KEY: what"
// for another format, a newer version, or a missing, misspelt or bad field.
struct AmiGruGeneratorFile {
  std::vector<std::string> joints;
  int phase_joint = 0;
  Eigen::VectorXd input_mean, input_scale, output_mean, output_scale, kappa;
  std::vector<double> training_loss;
  std::vector<int> training_subjects;
  unsigned long long training_seed = 0;
  std::string training_lr_schedule;
  double training_input_noise = 0.0;
};
AmiGruGeneratorFile AmiGruGeneratorFileFromJson(const std::string& text, const std::string& source);

// Training, one epoch at a time (the CLI's progress bar, the GUI's background
// job). The network and its Adam state live here; generator() is a snapshot.
class AmiGruTraining {
 public:
  AmiGruTraining(const AmiGruDataset& data, const AmiGruTrainOptions& options);
  ~AmiGruTraining();
  // One pass over the data in mini-batches; returns the mean loss (eq. 4, standardised units).
  double epoch();
  int epochsDone() const { return epochs_; }
  const std::vector<double>& losses() const { return losses_; }
  AmiGruGenerator generator() const;

 private:
  AmiGruDataset data_;
  AmiGruTrainOptions options_;
  std::vector<Eigen::MatrixXd> targets_;  // standardised
  Eigen::MatrixXd inputs_;                // standardised
  Eigen::VectorXd in_mean_, in_scale_, out_mean_, out_scale_, kappa_;
  std::optional<GruTrainer> trainer_;
  std::vector<int> order_;
  unsigned long long shuffle_state_ = 0;
  AmiDraws noise_draws_;
  int epochs_ = 0;
  std::vector<double> losses_;
};

// Adds sigma x N(0, 1) to every entry of `inputs` (sequences x features,
// standardised) but column `exact_column` (w), with draws from `draws`.
// sigma = 0 changes nothing and draws nothing.
void AddGruInputNoise(Eigen::Ref<Eigen::MatrixXd> inputs, int exact_column, double sigma, AmiDraws& draws);

// The learning rate of epoch `epoch` (0-based) of options.epochs under options.lr_schedule.
double AmiGruLearningRate(const AmiGruTrainOptions& options, int epoch);

// Trains options.epochs epochs; `progress(epoch, loss)` after each (may be empty).
AmiGruGenerator TrainAmiGru(const AmiGruDataset& data, const AmiGruTrainOptions& options,
                            const std::function<void(int, double)>& progress = {});

// Multi-Joint AMI, n.d., Table III: each test subject (default 11..15) performs each
// variation at the normal speed (GenerateFistBump with its factors: a natively
// performed variation, not a resampled one); the generator gets the
// recording's input vector; RMSE (rad) over 180 samples between the generated
// and the recorded angles of the two largest-kappa joints, averaged over the
// subjects. Paper: 0.02-0.07.
struct AmiGruTableRow {
  std::string variation;
  double amplitude = 1.0, frequency = 1.0;
  double rmse_first = 0.0, rmse_second = 0.0;   // ours (rad)
  double paper_first = 0.0, paper_second = 0.0;  // Multi-Joint AMI, n.d., Table III
};
struct AmiGruTable {
  std::string first_joint, second_joint;
  std::vector<AmiGruTableRow> rows;
};
AmiGruTable AmiGruTableThree(const AmiGruGenerator& generator, const std::vector<int>& subjects = {},
                             unsigned long long seed = 1);

}  // namespace tb
