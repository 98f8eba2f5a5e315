// The AMI tab's "Multi-joint (Multi-Joint AMI, n.d.)" sub-tab: the GRU generator (train it
// in a background job with its loss curve, or load one), the person (a
// generated fist-bump subject with a deliberate variation, or a CSV), the
// fuzzy sets and rules (edit them and see the factors for a cost and range
// change), and the loop on the scene's robot (AmiMultiJointTask through the
// one runner and recorder): the joint weights, the SODTW cost per person cycle
// as it runs, the compounded factors, and per joint the person, the old and
// the new reference (Multi-Joint AMI, n.d., Figs. 9-13).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/gru_generator.h"
#include "engine/workflows/ami/multijoint_task.h"
#include "ui/panels/task_run.h"
#include "ui/widgets/ui_rect.h"
#include "ui/workbench.h"

namespace tb {

class AmiMultiJointSection {
 public:
  explicit AmiMultiJointSection(Workbench& wb);
  ~AmiMultiJointSection();
  void draw();

  // Named widgets of the last frame: "mj_train", "mj_input_noise", "mj_table3", "mj_schedule_cosine",
  // "mj_schedule_constant", "mj_schedule_step", "mj_run", "mj_stop",
  // "mj_make_person", "mj_rules" (the rules' tree node), "mj_rule_<i>" (rule
  // i's text field), "mj_apply_rules"; invalid if not drawn.
  UiRect itemRect(const std::string& name) const;

  void setModelPath(const std::string& stem);
  const std::string& modelPath() const { return model_; }
  void setTrainingEpochs(int epochs) { train_epochs_ = epochs; }
  void setTrainingSubjects(const std::string& s);
  void setTrainingHidden(int hidden) { train_hidden_ = hidden; }
  void selectSubject(int number, int speed, double amplitude, double frequency);
  const std::string& personPath() const { return person_; }
  bool training() const { return training_; }
  const char* trainingSchedule() const;
  float trainingInputNoise() const { return train_input_noise_; }
  const std::vector<float>& trainingCurve() const { return curve_; }
  // Multi-Joint AMI, n.d., Table III for the current model (the "Table III"
  // button, a background job): empty until one was computed; cleared when the
  // model changes.
  const std::optional<AmiGruTable>& tableThree() const { return table_; }

  // The rule base being edited; setRules replaces it (the editor's Apply does
  // the same from its fields) and hands it to a running loop at the frame's
  // sync point, from the next closed person cycle on; previewFactors() is the
  // preview at (cost, range).
  const FuzzyEngine& rules() const { return rules_; }
  void setRules(const FuzzyEngine& rules);
  void setPreview(double cost, double range);
  std::pair<double, double> previewFactors() const;  // amplitude, frequency

  const AmiMultiJointTask* task() const { return static_cast<const AmiMultiJointTask*>(run_.task()); }
  bool running() const { return run_.active(); }
  std::string runRecording() const { return run_.folder(); }
  const TaskRun& run() const { return run_; }

 private:
  void remember(const std::string& name);
  void startTraining();
  void startTableThree();
  void makePerson();
  void startRun();
  AmiMultiJointTask* mutableTask() { return static_cast<AmiMultiJointTask*>(run_.task()); }
  void loadRulesEditor();
  void applyRulesEditor();
  void drawModel();
  void drawPerson();
  void drawRules();
  void drawRun();

  Workbench& wb_;
  ItemRects rects_;
  std::string scratch_;
  int scratch_count_ = 0;
  // the model
  std::string model_;
  char model_buf_[512] = "";
  int train_epochs_ = 100, train_hidden_ = 32;
  float train_input_noise_ = 0.3f;  // AmiGruTrainOptions::input_noise, the CLI's default
  int train_schedule_ = 0;  // index into kAmiGruSchedules: cosine (the CLI's default), constant, step
  char subjects_buf_[64] = "1-10";
  struct Shared {
    std::mutex mutex;
    std::vector<float> loss;
  };
  std::shared_ptr<Shared> shared_;
  bool training_ = false;
  bool tabling_ = false;
  std::optional<AmiGruTable> table_;
  int table_generation_ = 0;  // bumped by setModelPath: a table of an older model is dropped
  std::vector<float> curve_;
  // the person
  int subject_ = 12, speed_ = 1;
  float amplitude_ = 1.0f, frequency_ = 1.0f;
  std::string person_;
  char person_buf_[512] = "";
  // the rules and their editor (set points and rule texts)
  FuzzyEngine rules_;
  std::vector<std::vector<std::array<float, 4>>> edit_points_;  // per variable (inputs then outputs), per set
  std::vector<std::string> edit_rules_;
  float preview_cost_ = 25.8f, preview_range_ = 1.0f;
  // the run: an AmiMultiJointTask on the scene's simulation
  TaskRun run_;
  std::vector<float> plot_costs_, plot_open_;
};

}  // namespace tb
