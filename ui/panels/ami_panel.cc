#include "ui/panels/ami_panel.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>


#include <imgui.h>

#include "engine/core/error.h"
#include "engine/learning/backend.h"
#include "engine/scene/scene.h"
#include "engine/workflows/ami/arm_retarget.h"
#include "engine/workflows/ami/ddpg_estimator.h"
#include "ui/gui_settings.h"
#include "ui/panels/panels.h"
#include "ui/widgets/plot.h"
#include "engine/core/atomic_file.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

void copyTo(char* buf, size_t n, const std::string& s) {
  std::strncpy(buf, s.c_str(), n - 1);
  buf[n - 1] = '\0';
}

// Taghavi et al.'s colours: the default in blue, the person in red, the learned
// sequence in yellow (Figs. 4-5); DDPG's in green beside the fast one.
const ImU32 kDefault = IM_COL32(90, 150, 255, 255);
const ImU32 kPerson = IM_COL32(240, 80, 70, 255);
const ImU32 kFast = IM_COL32(240, 210, 60, 255);
const ImU32 kDdpg = IM_COL32(110, 220, 120, 255);
const ImU32 kGrey = IM_COL32(170, 170, 170, 255);
const ImVec4 kNote(0.65f, 0.75f, 0.85f, 1.0f);

// The panel's plots (ui/widgets/plot.h): a legend, the y range at the left,
// the x extent below; `marks` are vertical lines at fractions of the width.
void AmiPlot(const char* id, const std::vector<PlotSeries>& series, float height, const char* x_label,
             const std::vector<float>* marks = nullptr, size_t x_slots = 0) {
  PlotOptions o;
  o.height = height;
  o.x_label = x_label;
  o.marks = marks;
  o.x_slots = x_slots;
  Plot(id, series, o);
}

std::vector<float> ToFloats(const Eigen::VectorXd& v) {
  std::vector<float> out(size_t(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out[size_t(i)] = float(v[i]);
  return out;
}

}  // namespace

AmiPanel::AmiPanel(Workbench& wb) : wb_(wb), run_(wb, {"AMI replay", "ami_replay", "teachbench-ami-runs"}) {
  copyTo(recording_buf_, sizeof recording_buf_, wb_.outputPath("ami_run_recording"));
  copyTo(export_buf_, sizeof export_buf_, wb_.outputPath("ami_adapted.csv"));
  RegisterDdpgEstimator();
  try {
    const std::string dir = AssetsDir() + "/ami";
    const SubjectManifest m = LoadSubjectManifest(dir + "/subjects.json");
    subjects_ = m.subjects;
    for (const std::string& f : m.files) subject_files_.push_back((fs::path(dir) / f).string());
    copyTo(default_buf_, sizeof default_buf_, (fs::path(dir) / m.default_file).replace_extension(".json").string());
  } catch (const UserError& e) {
    wb_.post(Message::kWarning, std::string("AMI: no generated subjects: ") + e.what());
  }
  for (size_t k = 0; k < subjects_.size(); ++k)
    if (subjects_[k].id == "fast_01") subject_ = int(k);
  wb_.onSceneOpened([this] { rebind(); });
  rebind();
  multijoint_ = std::make_unique<AmiMultiJointSection>(wb_);
}

AmiPanel::~AmiPanel() = default;

UiRect AmiPanel::itemRect(const std::string& name) const { return rects_.find(name); }
void AmiPanel::remember(const std::string& name) { rects_.rememberLastItem(name); }

void AmiPanel::setDefaultPath(const std::string& path) { copyTo(default_buf_, sizeof default_buf_, path); }
void AmiPanel::setPersonPath(const std::string& path) { copyTo(person_buf_, sizeof person_buf_, path); }
void AmiPanel::setRecordingPath(const std::string& path) { copyTo(recording_buf_, sizeof recording_buf_, path); }
void AmiPanel::setExportPath(const std::string& path) { copyTo(export_buf_, sizeof export_buf_, path); }

void AmiPanel::selectSubject(const std::string& id) {
  for (size_t k = 0; k < subjects_.size(); ++k)
    if (subjects_[k].id == id) subject_ = int(k);
}

void AmiPanel::rebind() {
  // a new scene replaced the simulation the replay was attached to
  if (bound_ != wb_.simulation()) run_.sceneChanged();
  run_.stop();
  bound_ = wb_.simulation();
}

// ---- inputs and adaptation ---------------------------------------------------------

void AmiPanel::loadInputs(const std::string& default_path, const std::string& person_path, const std::string& label) {
  try {
    std::optional<RetargetRobot> robot;
    if ((IsSkeletonPath(default_path) || IsSkeletonPath(person_path)) && bound_) {
      const SceneDesc& d = bound_->scene().desc();
      const int r = std::max(0, bound_->findRobot(d.workflow.robot));
      robot = MakeRetargetRobot(bound_->robot(r).model, d.workflow.arm_links,
                                bound_->world().q(bound_->robot(r).world_index), d.source_path);
    }
    const DefaultMotion dm = LoadAmiDefaultMotion(default_path, robot ? &*robot : nullptr);
    const JointRecording person = LoadAmiRecording(person_path, robot ? &*robot : nullptr);
    // the scene's joint when both have it, else the person's widest
    std::string joint;
    if (bound_) {
      const std::string& j = bound_->scene().desc().workflow.joint;
      if (!j.empty() && person.column(j) >= 0 && dm.samples.column(j) >= 0) joint = j;
    }
    input_ = PrepareAdaptation(dm, person, joint);
    // the replay plays what was loaded and adapted here: its task reads and adapts nothing again
    auto replay = std::make_shared<AmiReplayInputs>();
    replay->default_motion = dm;
    replay->person = person;
    replay->adaptation = std::make_shared<const AdaptationInput>(*input_);
    replay_inputs_ = std::move(replay);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  default_path_ = default_path;
  person_path_ = person_path;
  person_label_ = label;
  fast_.reset();
  ddpg_.reset();
  curve_reward_.clear();
  curve_alpha_.clear();
  curve_w_.clear();
  input_note_.clear();
  for (const std::string& n : input_->notes) input_note_ += (input_note_.empty() ? "" : "; ") + n;
  paper_percent_ = -1;
  for (const SubjectSpec& s : subjects_)
    if (s.id == label && std::isfinite(s.paper_decrease_percent)) paper_percent_ = s.paper_decrease_percent;
  plot_person_ = ToFloats(input_->person);
  const int n = int(input_->person.size());
  plot_default_ = input_->default_samples.size() >= n ? ToFloats(input_->default_samples.head(n))
                                                      : ToFloats(SampleFourier(input_->default_series, n));
  plot_fast_.clear();
  plot_ddpg_.clear();
}

void AmiPanel::adaptFast() {
  if (!input_) return;
  FastEstimator est;
  try {
    fast_ = Adapt(*input_, est, SafeRange{}, DtwCost::kAbs);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  plot_fast_ = ToFloats(SampleAdapted(input_->default_series, fast_->estimate.alpha, fast_->estimate.w,
                                      int(input_->person.size())));
}

void AmiPanel::startTraining() {
  if (!input_ || training_) return;
  if (!TorchAvailable()) {
    wb_.post(Message::kError, NoTorchMessage());
    return;
  }
  shared_ = std::make_shared<Shared>();
  curve_reward_.clear();
  curve_alpha_.clear();
  curve_w_.clear();
  training_ = true;  // the last answer (ddpg_) stays until this training ends
  auto shared = shared_;
  auto input = std::make_shared<AdaptationInput>(*input_);
  auto result = std::make_shared<std::optional<AdaptationResult>>();
  EstimatorSettings settings;
  settings.episodes = std::max(1, train_episodes_);
  settings.seed = unsigned(train_seed_);
  wb_.startJob(
      "DDPG training",
      [shared, input, result, settings](Job::Context& ctx) {
        DdpgEstimator est(settings);
        std::atomic<bool> stop{false};
        est.cancel = &stop;
        est.on_episode = [&](const AmiEpisode& e) {
          {
            std::lock_guard<std::mutex> lock(shared->mutex);
            shared->reward.push_back(float(e.reward));
            shared->alpha.push_back(float(e.alpha_ave));
            shared->w.push_back(float(e.w_ave));
          }
          char status[96];
          std::snprintf(status, sizeof status, "episode %d/%d: reward %.2f", e.episode, settings.episodes, e.reward);
          ctx.progress(double(e.episode) / settings.episodes, status);
          stop = ctx.cancelled();
        };
        *result = Adapt(*input, est, SafeRange{}, DtwCost::kAbs);
      },
      [this, shared, result, episodes = settings.episodes](Job& job) {
        if (shared_ != shared) return;  // another training replaced it
        training_ = false;
        pollTraining();
        if (!job.error().empty()) {
          wb_.post(Message::kError, "DDPG training: " + job.error());
          return;
        }
        if (job.cancelRequested() && int(curve_reward_.size()) < episodes) {
          // never a half-trained answer: the table keeps the last finished one
          wb_.post(Message::kInfo, "DDPG training cancelled at episode " + std::to_string(curve_reward_.size()) +
                                       " of " + std::to_string(episodes) + "; the DDPG result is unchanged");
          return;
        }
        if (!*result || !input_) return;
        ddpg_ = **result;
        plot_ddpg_ = ToFloats(SampleAdapted(input_->default_series, ddpg_->estimate.alpha, ddpg_->estimate.w,
                                            int(input_->person.size())));
        wb_.post(Message::kInfo, "DDPG: alpha " + std::to_string(ddpg_->estimate.alpha) + ", w " +
                                     std::to_string(ddpg_->estimate.w) + " after " +
                                     std::to_string(ddpg_->estimate.curve_reward.size()) + " episodes");
      });
}

void AmiPanel::pollTraining() {
  if (!shared_) return;
  std::lock_guard<std::mutex> lock(shared_->mutex);
  curve_reward_ = shared_->reward;
  curve_alpha_ = shared_->alpha;
  curve_w_ = shared_->w;
}

void AmiPanel::exportAdapted(const std::string& path) {
  const AdaptationResult* r = ddpg_ ? &*ddpg_ : fast_ ? &*fast_ : nullptr;
  if (!input_ || !r) ThrowUserError(path, "", "nothing adapted yet: load a person and press Adapt (fast) or Train DDPG");
  JointRecording rec;
  rec.joints = {input_->joint};
  rec.angles = SampleAdapted(input_->default_series, r->estimate.alpha, r->estimate.w,
                             int(input_->default_samples.size()));
  MakeParentFolders(path);
  SaveJointRecording(path, rec);
  copyTo(export_buf_, sizeof export_buf_, path);
}

// ---- the replay ----------------------------------------------------------------------

AmiReplayConfig AmiPanel::replayConfig() const {
  AmiReplayConfig c;
  c.default_path = default_path_;
  c.person_path = person_path_;
  c.joint = input_ ? input_->joint : "";
  c.method = replay_method_ == 1 ? "fast" : "ddpg";
  c.r_m = r_m_;
  c.episodes_per_second = episodes_per_second_;
  c.seed = unsigned(train_seed_);
  c.background_learner = !deterministic_;
  c.loaded = replay_inputs_;
  return c;
}

// Every replay goes through the workflow's Task and the one recorder, from the
// scene's initial state, into a scratch folder ("Save run" copies it).
void AmiPanel::startReplay(bool paused) {
  Simulation* sim = wb_.simulation();
  if (!sim || !input_ || wb_.simulationBusy()) return;
  TaskRun::Start st;
  try {
    st.task = std::make_unique<AmiReplayTask>(replayConfig(), ConfigSource{"AMI panel", {}});
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  st.recorder = AmiRecorderOptions();
  st.seconds = double(replay_seconds_);
  st.paused = paused;
  run_.start(std::move(st));
}

// The rest of the replay in a background job that steps the simulation in
// slices under the workbench's lock (the view keeps drawing the arm).
void AmiPanel::runToEnd() {
  if (wb_.simulationBusy()) return;
  if (!run_.active()) startReplay(true);
  run_.runToEnd();
}

// ---- drawing -------------------------------------------------------------------------

void AmiPanel::draw() {
  if (wb_.simulation() != bound_) rebind();
  if (training_) pollTraining();
  run_.poll();
  // the side panel is 400 px: short labels, fields at 60 %, buttons on their own rows
  ImGui::PushItemWidth(std::floor(ImGui::GetContentRegionAvail().x * 0.6f));
  // sub-tabs: Taghavi et al.'s single joint, Multi-Joint AMI's multi-joint loop
  const int select = select_tab_;
  select_tab_ = -1;
  if (ImGui::BeginTabBar("ami_seeds")) {
    if (ImGui::BeginTabItem("Single joint", nullptr, select == 0 ? ImGuiTabItemFlags_SetSelected : 0)) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(kNote, "Adaptive motion imitation (Taghavi et al., n.d.): the robot's cyclic motion "
                                "F_m(i) = a0 + alpha [sum_k a_k cos(k w' i) + b_k sin(k w' i)] "
                                "takes the person's shape alpha and speed w'.");
      ImGui::PopTextWrapPos();
      drawInputs();
      if (input_) {
        drawSequences();
        drawAdapt();
        drawTraining();
      }
      if (Simulation* sim = wb_.simulation()) drawReplay(*sim);
      drawExport();
      ImGui::EndTabItem();
    }
    if (ImGui::BeginTabItem("Multi-joint", nullptr, select == 1 ? ImGuiTabItemFlags_SetSelected : 0)) {
      multijoint_->draw();
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  ImGui::PopItemWidth();
}

void AmiPanel::drawInputs() {
  if (!ImGui::TreeNodeEx("Default motion and person", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::InputText("default", default_buf_, sizeof default_buf_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The robot's default motion: CSV (t, joints), Fourier JSON or NTU .skeleton");
  std::vector<const char*> names;
  std::vector<std::string> labels;
  for (const SubjectSpec& s : subjects_) {
    char l[96];
    std::snprintf(l, sizeof l, "%s  w %.3f", s.id.c_str(), s.w);
    labels.push_back(l);
  }
  for (const std::string& l : labels) names.push_back(l.c_str());
  if (!names.empty()) {
    ImGui::Combo("subject", &subject_, names.data(), int(names.size()));
    remember("subject");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Generated people (assets/ami): 11 slow, 6 fast, 7 carrying a weight;\n"
                        "w is the generator's speed factor (default 0.11 rad/sample)");
  }
  ImGui::InputText("person", person_buf_, sizeof person_buf_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A person's recording: CSV (t, joints, 22 ms) or an NTU .skeleton clip,\n"
                      "retargeted onto this scene's robot by its inverse kinematics");
  if (!names.empty()) {
    if (ImGui::Button("Load subject")) {
      const size_t k = size_t(std::clamp(subject_, 0, int(subjects_.size()) - 1));
      loadInputs(default_buf_, subject_files_[k], subjects_[k].id);
    }
    remember("load_subject");
    ImGui::SameLine();
  }
  if (ImGui::Button("Load person file")) loadInputs(default_buf_, person_buf_, fs::path(person_buf_).filename().string());
  remember("load_person");
  if (input_) {
    const AdaptationInput& in = *input_;
    ImGui::PushTextWrapPos(0.0f);
    ImGui::Text("%s: %s, %d samples (%.2f s)", in.joint.c_str(), person_label_.c_str(), int(in.person.size()),
                in.person.size() * kAmiSamplePeriod);
    ImGui::TextDisabled("default: w %.4f rad/sample (%d samples a cycle), fit rms %.4f rad", in.default_series.w,
                        in.default_series.cycleSamples(), in.default_fit_rms);
    ImGui::PopTextWrapPos();
    if (!input_note_.empty()) ImGui::TextWrapped("note: %s", input_note_.c_str());
  } else {
    ImGui::TextDisabled("load a subject (or a CSV / .skeleton person)");
  }
  ImGui::TreePop();
}

void AmiPanel::drawSequences() {
  if (!ImGui::TreeNodeEx("Sequences (Figs. 4-5)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  std::vector<PlotSeries> s = {{&plot_default_, kDefault, "default"}, {&plot_person_, kPerson, "person"}};
  if (!plot_fast_.empty()) s.push_back({&plot_fast_, kFast, "fast"});
  if (!plot_ddpg_.empty()) s.push_back({&plot_ddpg_, kDdpg, "DDPG"});
  char x[96];
  std::snprintf(x, sizeof x, "%s (rad) over samples 0..%d (22 ms)", input_->joint.c_str(), int(plot_person_.size()) - 1);
  AmiPlot("sequences", s, 110, x);
  ImGui::TreePop();
}

void AmiPanel::drawAdapt() {
  if (!ImGui::TreeNodeEx("Factors and DTW (Tables 3-4)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::Button("Adapt (fast)")) adaptFast();
  remember("adapt_fast");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Minimise sum |phi(i) - F_m(i)| directly: the exact alpha (a weighted median)\n"
                      "for each w', a grid and golden refinement over w'. No training.");
  ImGui::SameLine();
  ImGui::TextDisabled("(DDPG: train below)");
  const AdaptationResult* any = fast_ ? &*fast_ : ddpg_ ? &*ddpg_ : nullptr;
  if (any)
    ImGui::Text("DTW (abs) over one default cycle (%d samples):\nperson vs default %.3f", any->quality.cycle_samples,
                any->quality.dtw_default);
  if (ImGui::BeginTable("answers", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    for (const char* h : {"", "alpha", "w'", "R", "DTW", "decr."}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    auto row = [](const char* name, ImU32 colour, const AdaptationResult* r, double alpha, double w) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(colour), "%s", name);
      ImGui::TableNextColumn();
      if (r || alpha > 0) ImGui::Text("%.3f", r ? r->estimate.alpha : alpha);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (r || w > 0) ImGui::Text("%.4f", r ? r->estimate.w : w);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (r) ImGui::Text("%.1f", r->estimate.episodic_reward);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (r) ImGui::Text("%.3f", r->quality.dtw_adapted);
      else ImGui::TextDisabled("-");
      ImGui::TableNextColumn();
      if (r) ImGui::Text("%.1f%%", r->quality.decrease_percent);
      else ImGui::TextDisabled("-");
    };
    row("default", kDefault, nullptr, 1.0, input_->default_series.w);
    row("fast", kFast, fastResult(), 0, 0);
    row("DDPG", kDdpg, ddpgResult(), 0, 0);
    ImGui::EndTable();
  }
  ImGui::TextDisabled("R: eq. (4) with the factors held constant (rad)");
  if (paper_percent_ >= 0) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(kNote, "the paper (Taghavi et al.) reports %.1f %% for its subject %s", paper_percent_, person_label_.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::TreePop();
}

void AmiPanel::drawTraining() {
  if (!ImGui::TreeNodeEx("DDPG training (Fig. 3)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::SliderInt("episodes", &train_episodes_, 10, 3000);
  ImGui::InputInt("seed", &train_seed_, 0);
  const bool busy = training_;
  if (busy) ImGui::BeginDisabled();
  if (ImGui::Button("Train DDPG")) startTraining();
  if (busy) ImGui::EndDisabled();
  remember("train_ddpg");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Taghavi et al., n.d., Tables 1-2: actor/critic with targets, replay buffer, Gaussian noise,\n"
                      "gamma 0.99, tau 0.005; one action {alpha, w'} per sample, reward -|phi - F_m|.\n"
                      "Runs in the background; the curves update live.");
  if (training_) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "episode %d / %d", int(curve_reward_.size()), train_episodes_);
  }
  if (!curve_reward_.empty()) {
    AmiPlot("reward", {{&curve_reward_, kPerson, "(a) episodic reward R (rad)"}}, 60, "");
    AmiPlot("alpha", {{&curve_alpha_, kFast, "(b) alpha_ave"}}, 45, "");
    AmiPlot("w", {{&curve_w_, kDdpg, "(c) w_ave (rad/sample)"}}, 45, "episode");
  } else {
    ImGui::TextDisabled("no training yet");
  }
  ImGui::TreePop();
}

void AmiPanel::drawReplay(Simulation& sim) {
  if (!ImGui::TreeNodeEx("Replay on the robot (R_m rule, Taghavi et al. §IV)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const SceneDesc& d = sim.scene().desc();
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s's %s, a sample every 22 ms to its PD servo", d.workflow.robot.c_str(),
                      d.workflow.joint.empty() ? "joint" : d.workflow.joint.c_str());
  ImGui::PopTextWrapPos();
  ImGui::SliderFloat("initial R_m", &r_m_, -200.0f, 0.0f, "%.1f");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The paper tried -100 and -35: switch when an episode's reward beats it");
  const char* methods[] = {"ddpg", "fast (per window)"};
  ImGui::Combo("learner", &replay_method_, methods, 2);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("ddpg: episode after episode on the recording; fast: each new window of the\n"
                      "person's samples (one default cycle) is an episode");
  ImGui::SliderFloat("seconds", &replay_seconds_, 2.0f, 120.0f, "%.0f");
  ImGui::Checkbox("headless pacing", &deterministic_);
  remember("deterministic");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("On: the learner runs a set number of episodes per simulated second, as\n"
                      "`teachbench ami replay` does (the same recording). Off: DDPG trains on a\n"
                      "worker thread as fast as it can while the robot plays.");
  if (deterministic_) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(50);
    ImGui::InputFloat("episodes/s", &episodes_per_second_, 0, 0, "%.1f");
  }
  const bool no_input = !input_;
  if (no_input) ImGui::BeginDisabled();
  if (ImGui::Button("Replay")) wb_.enqueue([this] { startReplay(false); });
  remember("replay");
  ImGui::SameLine();
  if (ImGui::Button("Run to end")) wb_.enqueue([this] { runToEnd(); });
  remember("run_to_end");
  if (no_input) ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Stop")) wb_.enqueue([this] { run_.finish(); });
  remember("stop_replay");
  if (!replayTask()) {
    ImGui::TextDisabled("%s", run_.state() == TaskRun::State::kIdle ? "not replaying" : run_.stateLine().c_str());
    ImGui::TreePop();
    return;
  }
  const AmiReplayTask& t = *replayTask();
  const TaskSession* session = run_.session();
  const Factors f = t.factors();
  if (run_.background()) ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "%s", run_.stateLine().c_str());
  else ImGui::TextDisabled("%s", run_.stateLine().c_str());
  ImGui::PushTextWrapPos(0.0f);
  ImGui::Text("t %.2f s, %d episodes, %d switches, R_m %.2f", session ? session->elapsed() : 0.0,
              int(t.episodes().size()), int(t.switches().size()), t.rM());
  ImGui::Text("playing alpha %.3f, w' %.4f rad/sample", f.alpha, f.w);
  // the estimators above know nothing of the robot: say why the replay plays less
  if (const AdaptationResult* est = ddpg_ ? &*ddpg_ : fast_ ? &*fast_ : nullptr; est && input_) {
    const std::string why = ExplainAlphaBound(input_->default_series, t.range(), f.w, est->estimate.alpha, t.robotJoint());
    if (!why.empty() && f.alpha < est->estimate.alpha - 1e-3)
      ImGui::TextColored(kNote, "alpha is held below the %s estimate %.3f: %s (the estimators above leave out the "
                                "robot's limits; Taghavi et al. bound the factors to a safe range too)",
                         est->estimate.method.c_str(), est->estimate.alpha, why.c_str());
  }
  ImGui::TextDisabled("%s: command %.3f, actual %.3f, rms error %.4f rad", t.robotJoint().c_str(), t.command(),
                      t.actual(), t.rmsTrackingError());
  ImGui::PopTextWrapPos();
  // the timeline over the run's seconds: R_m and the last episode's reward
  // (held until the next), switches as vertical lines
  plot_reward_.clear();
  plot_rm_.clear();
  switch_marks_.clear();
  const double span = std::max(1e-6, double(replay_seconds_));
  const double now = session ? session->elapsed() : 0.0;
  constexpr int kSlots = 240;
  size_t next = 0;
  double reward = NAN, rm = r_m_;
  const auto& eps = t.episodes();
  for (int b = 0; b < kSlots && b * span / (kSlots - 1) <= now + 1e-9; ++b) {
    const double tb = b * span / (kSlots - 1);
    for (; next < eps.size() && eps[next].t <= tb; ++next) {
      reward = std::max(eps[next].reward, -300.0);
      rm = eps[next].r_m;
    }
    plot_reward_.push_back(float(std::isnan(reward) ? rm : reward));
    plot_rm_.push_back(float(rm));
  }
  for (const AmiSwitch& s : t.switches()) switch_marks_.push_back(float(s.t / span));
  char xl[96];
  std::snprintf(xl, sizeof xl, "time 0..%.0f s; switches in magenta", span);
  AmiPlot("timeline", {{&plot_reward_, kGrey, "episode's reward"}, {&plot_rm_, kPerson, "R_m"}}, 80, xl,
       &switch_marks_, kSlots);
  // the command and the joint over the last 4.4 s (200 samples)
  t.history(plot_command_, plot_actual_);
  AmiPlot("joint", {{&plot_command_, kFast, "commanded"}, {&plot_actual_, kDefault, "actual"}}, 60,
       "the last 200 samples (4.4 s), rad");
  ImGui::TextDisabled("last switches: t, episode, reward -> alpha, w'");
  const auto& sw = t.switches();
  for (size_t k = sw.size() > 6 ? sw.size() - 6 : 0; k < sw.size(); ++k)
    ImGui::Text(" %6.2f s  #%d  %.2f -> %.3f, %.4f", sw[k].t, sw[k].episode, sw[k].reward, sw[k].alpha, sw[k].w);
  if (!t.failure().empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "failed: %s", t.failure().c_str());
  ImGui::TreePop();
}

void AmiPanel::drawExport() {
  if (!ImGui::TreeNodeEx("Export", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::InputText("adapted CSV", export_buf_, sizeof export_buf_);
  if (ImGui::Button("Export adapted motion")) {
    try {
      exportAdapted(export_buf_);
      wb_.post(Message::kInfo, std::string("wrote the adapted motion to ") + export_buf_);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("export_adapted");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("DDPG's factors when trained, else the fast ones; the default's length");
  ImGui::InputText("recording", recording_buf_, sizeof recording_buf_);
  const bool ended = run_.state() == TaskRun::State::kEnded;
  if (!ended) ImGui::BeginDisabled();
  if (ImGui::Button("Save run")) {
    // the replay's own recording (the one recorder's), copied where the user wants it
    try {
      const std::string to = recording_buf_;
      run_.saveCopy(to);
      wb_.post(Message::kInfo, "saved the replay to " + to);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  if (!ended) ImGui::EndDisabled();
  remember("save_run");
  ImGui::TreePop();
}

std::unique_ptr<Panel> MakeAmiPanel(Workbench& workbench) { return std::make_unique<AmiPanel>(workbench); }

}  // namespace tb
