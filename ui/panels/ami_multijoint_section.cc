#include "ui/panels/ami_multijoint_section.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>

#include <unistd.h>

#include <imgui.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/motion/sodtw.h"
#include "engine/scene/scene.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/gru_generator.h"
#include "engine/workflows/ami/people.h"
#include "engine/workflows/ami/task.h"
#include "ui/widgets/plot.h"
#include "engine/core/atomic_file.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

void CopyTo(char* buf, size_t n, const std::string& s) {
  std::strncpy(buf, s.c_str(), n - 1);
  buf[n - 1] = '\0';
}

const ImVec4 kNote(0.65f, 0.75f, 0.85f, 1.0f);
// AmiGruTrainOptions::lr_schedule's values, the default first
const char* const kAmiGruSchedules[3] = {"cosine", "constant", "step"};
const char* const kAmiGruScheduleHelp[3] = {
    "from the rate at the first epoch down to 2 % of it at the last, along half a cosine (the default)",
    "the same rate every epoch", "the rate, x0.5 from half the epochs, x0.25 from 3/4, x0.02 from 9/10"};
// person red, old reference grey, new reference yellow (Multi-Joint AMI, n.d., Figs. 9-13)
const ImU32 kThree[6] = {IM_COL32(240, 80, 70, 255), IM_COL32(150, 150, 150, 255), IM_COL32(240, 210, 60, 255),
                         IM_COL32(90, 150, 255, 255), IM_COL32(110, 220, 120, 255), IM_COL32(230, 120, 230, 255)};

std::vector<float> Column(const Eigen::MatrixXd& m, Eigen::Index c, Eigen::Index from = 0, Eigen::Index n = -1) {
  if (c >= m.cols()) return {};
  const Eigen::Index end = n < 0 ? m.rows() : std::min(m.rows(), from + n);
  std::vector<float> out;
  for (Eigen::Index i = std::max<Eigen::Index>(0, from); i < end; ++i) out.push_back(float(m(i, c)));
  return out;
}

}  // namespace

AmiMultiJointSection::AmiMultiJointSection(Workbench& wb) : wb_(wb) {
  scratch_ = (fs::temp_directory_path() / ("teachbench-ami-mj-" + std::to_string(::getpid()))).string();
  const std::string bundled = AssetsDir() + "/ami/models/fist_bump";
  if (tb::Exists(bundled + ".generator.json")) setModelPath(bundled);
  try {
    rules_ = FuzzyEngine::Load(AssetsDir() + "/ami/fuzzy_rules.json");
  } catch (const UserError& e) {
    wb_.post(Message::kWarning, std::string("AMI: no fuzzy rules: ") + e.what());
  }
  loadRulesEditor();
}

AmiMultiJointSection::~AmiMultiJointSection() {
  try {
    stopRun();
  } catch (const std::exception&) {
  }
  std::error_code ec;
  fs::remove_all(scratch_, ec);
}

UiRect AmiMultiJointSection::itemRect(const std::string& name) const { return rects_.find(name); }
void AmiMultiJointSection::remember(const std::string& name) { rects_.rememberLastItem(name); }

const char* AmiMultiJointSection::trainingSchedule() const {
  return kAmiGruSchedules[std::clamp(train_schedule_, 0, int(std::size(kAmiGruSchedules)) - 1)];
}

void AmiMultiJointSection::setModelPath(const std::string& stem) {
  model_ = stem;
  CopyTo(model_buf_, sizeof model_buf_, stem);
  table_.reset();
  ++table_generation_;
}

void AmiMultiJointSection::setTrainingSubjects(const std::string& s) { CopyTo(subjects_buf_, sizeof subjects_buf_, s); }

void AmiMultiJointSection::selectSubject(int number, int speed, double amplitude, double frequency) {
  subject_ = number;
  speed_ = speed;
  amplitude_ = float(amplitude);
  frequency_ = float(frequency);
}

void AmiMultiJointSection::setRules(const FuzzyEngine& rules) {
  rules_ = rules;
  loadRulesEditor();
  if (session_ && task_) wb_.enqueue([this, r = rules_] {
      if (task_) task_->setRules(r);
    });
}

void AmiMultiJointSection::setPreview(double cost, double range) {
  preview_cost_ = float(cost);
  preview_range_ = float(range);
}

std::pair<double, double> AmiMultiJointSection::previewFactors() const {
  if (rules_.inputs().size() < 2 || rules_.output("amplitude") < 0 || rules_.output("frequency") < 0) return {1.0, 1.0};
  const std::vector<double> out = rules_.infer({double(preview_cost_), double(preview_range_)});
  return {out[size_t(rules_.output("amplitude"))], out[size_t(rules_.output("frequency"))]};
}

void AmiMultiJointSection::loadRulesEditor() {
  edit_points_.clear();
  auto add = [&](const std::vector<FuzzyVariable>& vars) {
    for (const FuzzyVariable& v : vars) {
      std::vector<std::array<float, 4>> sets;
      for (const FuzzySet& s : v.sets) sets.push_back({float(s.p[0]), float(s.p[1]), float(s.p[2]), float(s.p[3])});
      edit_points_.push_back(sets);
    }
  };
  add(rules_.inputs());
  add(rules_.outputs());
  edit_rules_.clear();
  for (const FuzzyRule& r : rules_.rules()) edit_rules_.push_back(r.text);
}

// The edited points and rule texts back through the JSON reader, so an edit
// the engine would refuse (points out of order, an unknown set) is a message.
void AmiMultiJointSection::applyRulesEditor() {
  try {
    nlohmann::json j = nlohmann::json::parse(rules_.toJson());
    size_t k = 0;
    for (const char* group : {"inputs", "outputs"})
      for (auto& v : j[group]) {
        for (size_t s = 0; s < v["sets"].size() && k < edit_points_.size(); ++s) {
          const auto& p = edit_points_[k][s];
          const bool trap = v["sets"][s]["shape"] == "trapezoid";
          // an untouched set keeps its points exactly (the fields hold floats)
          bool changed = false;
          for (size_t i = 0; i < v["sets"][s]["points"].size() && i < 4; ++i)
            changed |= float(v["sets"][s]["points"][i].get<double>()) != p[i];
          if (!changed) continue;
          v["sets"][s]["points"] = trap ? nlohmann::json{p[0], p[1], p[2], p[3]} : nlohmann::json{p[0], p[1], p[2]};
        }
        ++k;
      }
    j["rules"] = edit_rules_;
    setRules(FuzzyEngine::FromJson(j.dump(), "the AMI panel's rules"));
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void AmiMultiJointSection::startTraining() {
  if (training_) return;
  if (!TorchAvailable()) {
    wb_.post(Message::kError, NoTorchMessage());
    return;
  }
  std::vector<int> subjects;
  try {
    subjects = ParseSubjectList(subjects_buf_, "subjects");
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  shared_ = std::make_shared<Shared>();
  curve_.clear();
  training_ = true;
  auto shared = shared_;
  const std::string stem = scratch_ + "/model-" + std::to_string(++scratch_count_);
  fs::create_directories(scratch_);
  AmiGruTrainOptions o;
  o.epochs = std::max(1, train_epochs_);
  o.gru_hidden = o.dense_hidden = std::max(1, train_hidden_);
  o.lr_schedule = trainingSchedule();
  o.input_noise = std::clamp(double(train_input_noise_), 0.0, 10.0);
  wb_.startJob(
      "GRU training",
      [shared, subjects, o, stem](Job::Context& ctx) {
        const AmiGruDataset data = FistBumpTrainingSet(subjects);
        AmiGruTraining t(data, o);
        for (int e = 0; e < o.epochs && !ctx.cancelled(); ++e) {
          const double loss = t.epoch();
          {
            std::lock_guard<std::mutex> lock(shared->mutex);
            shared->loss.push_back(float(loss));
          }
          char status[80];
          std::snprintf(status, sizeof status, "epoch %d/%d: loss %.4f", e + 1, o.epochs, loss);
          ctx.progress(double(e + 1) / o.epochs, status);
        }
        AmiGruGenerator g = t.generator();
        g.training_subjects = subjects;
        g.save(stem);
      },
      [this, shared, stem](Job& job) {
        if (shared_ != shared) return;
        training_ = false;
        {
          std::lock_guard<std::mutex> lock(shared->mutex);
          curve_ = shared->loss;
        }
        if (!job.error().empty()) {
          wb_.post(Message::kError, "GRU training: " + job.error());
          return;
        }
        setModelPath(stem);
        wb_.post(Message::kInfo, "GRU trained: " + stem);
      });
}

// Table III for the model in the field, in a background job (about a second:
// 25 generations and Fourier fits).
void AmiMultiJointSection::startTableThree() {
  if (tabling_) return;
  if (model_ != model_buf_) setModelPath(model_buf_);
  tabling_ = true;
  const std::string stem = model_;
  const int generation = table_generation_;
  auto result = std::make_shared<AmiGruTable>();
  wb_.startJob(
      "Table III",
      [stem, result](Job::Context& ctx) {
        ctx.progress(0.0, "Table III: " + stem);
        *result = AmiGruTableThree(AmiGruGenerator::Load(stem));
      },
      [this, result, generation](Job& job) {
        tabling_ = false;
        if (!job.error().empty()) {
          wb_.post(Message::kError, "Table III: " + job.error());
          return;
        }
        if (generation == table_generation_) table_ = *result;
      });
}

void AmiMultiJointSection::makePerson() {
  try {
    const FistBumpSubject s = FistBumpSubjects()[size_t(std::clamp(subject_, 1, kFistBumpSubjects) - 1)];
    const JointRecording r = GenerateFistBump(s, FistBumpSpeed(std::clamp(speed_, 0, 2)), amplitude_, frequency_);
    fs::create_directories(scratch_);
    const std::string path = scratch_ + "/person-" + std::to_string(++scratch_count_) + ".csv";
    SaveJointRecording(path, r);
    person_ = path;
    CopyTo(person_buf_, sizeof person_buf_, path);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void AmiMultiJointSection::stopRun() {
  if (session_ && !session_->finished()) session_->finish();
  session_.reset();
  task_ = nullptr;
}

void AmiMultiJointSection::startRun() {
  Simulation* sim = wb_.simulation();
  if (!sim || wb_.simulationBusy()) return;
  stopRun();
  sim->reset();
  model_ = model_buf_;
  person_ = person_buf_;
  TaskRecording rec;
  rec.dir = scratch_ + "/run-" + std::to_string(++scratch_count_);
  rec.info.scene = sim->scene().desc().source_path;
  rec.info.attributes["origin"] = "gui";
  rec.info.attributes["driver"] = "ami_multijoint";
  rec.options = AmiRecorderOptions();
  rec.options.writer.flush_every_sim_s = 0.5;
  try {
    AmiMultiJointConfig c;
    c.model = model_;
    c.person_path = person_;
    ValidateAmiMultiJointConfig(c, "AMI panel", [](const std::string& k) { return k; });
    auto task = std::make_unique<AmiMultiJointTask>(std::move(c));
    task->setRules(rules_);
    AmiMultiJointTask* t = task.get();
    const double seconds = t->duration() + 0.1;
    session_ = std::make_unique<TaskSession>(*sim, std::move(task), rec, seconds);
    task_ = t;
  } catch (const UserError& e) {
    session_.reset();
    task_ = nullptr;
    wb_.post(Message::kError, e.what());
    return;
  }
  run_dir_ = rec.dir;
  sim->control().run();
}

// ---- drawing ---------------------------------------------------------------------

void AmiMultiJointSection::draw() {
  if (training_ && shared_) {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    curve_ = shared_->loss;
  }
  if (session_ && !session_->finished() && session_->done()) {
    const RunOutcome status = session_->status();
    session_->finish();
    if (Simulation* s = wb_.simulation()) s->control().pause();
    if (!status.ok()) wb_.post(Message::kError, "AMI multi-joint: " + status.text());
  }
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextColored(kNote, "Multi-Joint AMI, n.d.: a GRU makes the robot's reference from Fourier amplitudes, the "
                            "frequency and the ranges; the person's SODTW cost per cycle goes through the "
                            "fuzzy rules into new inputs (a low cost: larger and slower).");
  ImGui::PopTextWrapPos();
  drawModel();
  drawPerson();
  drawRules();
  drawRun();
}

void AmiMultiJointSection::drawModel() {
  if (!ImGui::TreeNodeEx("GRU generator (Fig. 3)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::InputText("model", model_buf_, sizeof model_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("MODEL without extension: MODEL.pt, MODEL.json, MODEL.generator.json");
  ImGui::InputText("train subjects", subjects_buf_, sizeof subjects_buf_);
  ImGui::SliderInt("epochs", &train_epochs_, 1, 1000);
  ImGui::SliderFloat("input noise", &train_input_noise_, 0.0f, 1.0f, "%.2f");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Gaussian noise (sd, standardised units) on every input but w while training: keeps the\n"
                      "generator from learning the training subjects' own lags and offsets (0: none)");
  remember("mj_input_noise");
  // the learning rate per epoch (AmiGruTrainOptions): cosine lowers every Table III RMSE
  ImGui::TextUnformatted("learning rate");
  for (int i = 0; i < int(std::size(kAmiGruSchedules)); ++i) {
    ImGui::SameLine();
    ImGui::RadioButton(kAmiGruSchedules[i], &train_schedule_, i);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", kAmiGruScheduleHelp[i]);
    remember(std::string("mj_schedule_") + kAmiGruSchedules[i]);
  }
  const bool busy = training_;
  if (busy) ImGui::BeginDisabled();
  if (ImGui::Button("Train GRU")) startTraining();
  if (busy) ImGui::EndDisabled();
  remember("mj_train");
  if (training_) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "epoch %d / %d", int(curve_.size()), train_epochs_);
  }
  if (!curve_.empty()) {
    ImGui::TextDisabled("training loss (eq. 4, standardised) per epoch: %.4f", curve_.back());
    PlotMulti("gru_loss", {&curve_}, 50);
  }
  const bool tabling = tabling_;  // startTableThree sets it within the frame
  if (tabling) ImGui::BeginDisabled();
  if (ImGui::Button("Table III")) startTableThree();
  if (tabling) ImGui::EndDisabled();
  remember("mj_table3");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("RMSE (rad, 180 samples) of this model's reference against test subjects 11-15\n"
                      "performing each variation, on the two dominant joints, beside the paper's");
  if (table_) ImGui::TextDisabled("RMSE (rad): %s, then %s", table_->first_joint.c_str(), table_->second_joint.c_str());
  if (table_ && ImGui::BeginTable("mj_table3_rows", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("variation");
    ImGui::TableSetupColumn("ours");
    ImGui::TableSetupColumn("paper");
    ImGui::TableHeadersRow();
    for (const AmiGruTableRow& row : table_->rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(row.variation.c_str());
      ImGui::TableNextColumn();
      ImGui::Text("%.3f, %.3f", row.rmse_first, row.rmse_second);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f, %.2f", row.paper_first, row.paper_second);
    }
    ImGui::EndTable();
  }
  ImGui::TreePop();
}

void AmiMultiJointSection::drawPerson() {
  if (!ImGui::TreeNodeEx("Person", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::SliderInt("subject", &subject_, 1, kFistBumpSubjects);
  const char* speeds[] = {"slow", "normal", "fast"};
  ImGui::Combo("speed", &speed_, speeds, 3);
  ImGui::SliderFloat("amplitude x", &amplitude_, 0.5f, 1.5f, "%.2f");
  ImGui::SliderFloat("frequency x", &frequency_, 0.5f, 1.5f, "%.2f");
  if (ImGui::Button("Make person")) makePerson();
  remember("mj_make_person");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("A generated fist-bump subject (11-15 are the test subjects)\nwith a deliberate variation");
  ImGui::InputText("person CSV", person_buf_, sizeof person_buf_);
  ImGui::TreePop();
}

void AmiMultiJointSection::drawRules() {
  const bool open = ImGui::TreeNodeEx("Fuzzy rules (Fig. 2)");
  remember("mj_rules");
  if (!open) return;
  ImGui::SliderFloat("cost", &preview_cost_, 0.0f, 100.0f, "%.1f");
  ImGui::SliderFloat("range", &preview_range_, 0.0f, 2.0f, "%.2f");
  const auto [a, f] = previewFactors();
  ImGui::Text("-> amplitude x%.3f, frequency x%.3f", a, f);
  size_t k = 0;
  auto vars = [&](const std::vector<FuzzyVariable>& vs) {
    for (const FuzzyVariable& v : vs) {
      if (k >= edit_points_.size()) return;
      if (ImGui::TreeNode(v.name.c_str())) {
        for (size_t s = 0; s < v.sets.size() && s < edit_points_[k].size(); ++s) {
          ImGui::PushID(int(s));
          if (v.sets[s].trapezoid) ImGui::DragFloat4(v.sets[s].name.c_str(), edit_points_[k][s].data(), 0.01f);
          else ImGui::DragFloat3(v.sets[s].name.c_str(), edit_points_[k][s].data(), 0.01f);
          ImGui::PopID();
        }
        ImGui::TreePop();
      }
      ++k;
    }
  };
  vars(rules_.inputs());
  vars(rules_.outputs());
  for (size_t r = 0; r < edit_rules_.size(); ++r) {
    char buf[256];
    CopyTo(buf, sizeof buf, edit_rules_[r]);
    ImGui::PushID(int(1000 + r));
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##rule", buf, sizeof buf)) edit_rules_[r] = buf;
    remember("mj_rule_" + std::to_string(r));
    ImGui::PopID();
  }
  if (ImGui::Button("Apply rules")) applyRulesEditor();
  remember("mj_apply_rules");
  ImGui::TreePop();
}

void AmiMultiJointSection::drawRun() {
  if (!ImGui::TreeNodeEx("The loop on the robot", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::Button("Run loop")) wb_.enqueue([this] { startRun(); });
  remember("mj_run");
  ImGui::SameLine();
  if (ImGui::Button("Stop")) wb_.enqueue([this] { stopRun(); });
  remember("mj_stop");
  if (!task_) {
    ImGui::TextDisabled("not running");
    ImGui::TreePop();
    return;
  }
  const AmiMultiJointTask& t = *task_;
  std::string weights = "weights:";
  for (size_t j = 0; j < t.joints().size() && Eigen::Index(j) < t.kappa().size(); ++j) {
    char b[64];
    std::snprintf(b, sizeof b, " %s %.2f", t.joints()[j].c_str(), t.kappa()[Eigen::Index(j)]);
    weights += b;
  }
  ImGui::TextDisabled("%s", weights.c_str());
  ImGui::Text("%d cycles, %d references; amplitude x%.3f, frequency x%.3f; open cycle cost %.3f",
              int(t.segments().size()), t.references(), t.amplitudeTotal(), t.frequencyTotal(), t.openCost());
  plot_costs_.clear();
  for (const AmiSegmentStep& s : t.segments()) plot_costs_.push_back(float(s.cost));
  if (!plot_costs_.empty()) {
    ImGui::TextDisabled("SODTW cost per person cycle");
    PlotMulti("mj_costs", {&plot_costs_}, 45);
  }
  // per joint: the person's last cycle's worth of samples, the old and the new reference cycle
  const int shown = int(t.samplesSent()), m = int(t.reference().rows());
  for (size_t j = 0; j < t.joints().size(); ++j) {
    const std::vector<float> person = Column(t.person(), Eigen::Index(j), std::max(0, shown - m), m);
    const std::vector<float> old_ref = Column(t.previousReference(), Eigen::Index(j));
    const std::vector<float> new_ref = Column(t.reference(), Eigen::Index(j));
    ImGui::TextDisabled("%s: person (red), old (grey), new (yellow) reference", t.joints()[j].c_str());
    PlotMulti(t.joints()[j].c_str(), {&person, &old_ref, &new_ref}, 40, NAN, kThree);
  }
  ImGui::TreePop();
}

}  // namespace tb
