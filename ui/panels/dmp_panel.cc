#include "ui/panels/dmp_panel.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>


#include <imgui.h>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_io.h"
#include "engine/recording/export.h"
#include "engine/core/error.h"
#include "ui/gui_settings.h"
#include "ui/panels/panels.h"
#include "ui/widgets/plot.h"
#include "engine/core/atomic_file.h"

namespace tb {
namespace {

void copyTo(char* buf, size_t n, const std::string& s) {
  std::strncpy(buf, s.c_str(), n - 1);
  buf[n - 1] = '\0';
}

Eigen::Vector3f f3(const Eigen::Vector3d& v) { return v.cast<float>(); }

// A table column's header: "descending 1" -> "desc 1".
std::string shortMotionName(const std::string& name) {
  if (name.rfind("descending", 0) == 0) return "desc" + name.substr(10);
  if (name.rfind("ascending", 0) == 0) return "asc" + name.substr(9);
  return name;
}

}  // namespace

DmpPanel::DmpPanel(Workbench& wb) : wb_(wb), run_(wb, {"DMP run", "dmp_bed_bathing", "teachbench-runs"}) {
  run_.post_success = false;  // runEnded() says how it went
  run_.on_end = [this](const RunOutcome& outcome) { runEnded(outcome); };
  // the defaults go into the output folder, never the working folder
  setRecordingPath(wb_.outputPath("dmp_run_recording"));
  copyTo(export_buf_, sizeof export_buf_, wb_.outputPath("dmp_run_export.h5"));
  session_path_ = wb_.outputPath("dmp_session.json");
  copyTo(session_buf_, sizeof session_buf_, session_path_);
  dmp_path_ = wb_.outputPath("dmp.json");
  copyTo(dmp_buf_, sizeof dmp_buf_, dmp_path_);
  setZonesPath(wb_.outputPath("avoid_zones.json"));
  wb_.onSceneOpened([this] { rebind(); });
  rebind();
}

DmpPanel::~DmpPanel() = default;

UiRect DmpPanel::itemRect(const std::string& name) const { return rects_.find(name); }
void DmpPanel::remember(const std::string& name) { rects_.rememberLastItem(name); }

void DmpPanel::setZonesPath(const std::string& path) {
  zones_path_ = path;
  copyTo(zones_buf_, sizeof zones_buf_, path);
}

void DmpPanel::setRecordingPath(const std::string& path) {
  recording_path_ = path;
  copyTo(recording_buf_, sizeof recording_buf_, path);
}

void DmpPanel::rebind() {
  // a new scene replaced the simulation the run was attached to
  if (bound_ != wb_.simulation()) run_.sceneChanged();
  if (demo_recorder_ && bound_ != wb_.simulation()) demo_recorder_->orphan();
  demo_recorder_.reset();
  run_.stop();
  bound_ = wb_.simulation();
  motions_.clear();
  if (!bound_ || !bound_->scene().desc().person.present) return;
  try {
    if (!have_demo_) {
      demo_ = LoadWipeDemo(BundledWipeDemoPath(), LoadWipePairs(BundledWipePairsPath()));
      have_demo_ = true;
      demo_source_ = "bundled";
      demo_file_.clear();
    }
    motions_ = MakeWipeMotions(bound_->scene().person(), bound_->scene().desc().person.arm_pose == "flexed");
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  motion_ = segment_ = 0;
  dirty_ = true;
}

void DmpPanel::relearn() {
  dirty_ = false;
  if (!have_demo_ || motions_.empty()) return;
  BedBathingPlanOptions po;
  po.tau_scale = tau_scale_;
  po.dmp.K = K_;
  po.dmp.D = D_;
  po.dmp.bases = bases_;
  po.dmp.width_scale = width_;
  po.dmp.forcing = forcing_ == 0 ? ForcingMode::kGaussian : ForcingMode::kRosLinear;
  po.orientation = orientation_ == 0 ? OrientationMode::kQuaternion : OrientationMode::kComponents;
  po.align_demo = align_demo_;
  try {
    plan_ = MakeBedBathingPlan(demo_, motions_, po);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    plan_.clear();
    return;
  }
  ++relearn_count_;
  requestPreview();
  // the selected motion's rollouts and demo paths, and its first segment's plots
  rollout_paths_.clear();
  demo_paths_.clear();
  rollout_duration_ = 0;
  motion_ = std::clamp(motion_, 0, int(plan_.size()) - 1);
  const BedBathingMotion& m = plan_[size_t(motion_)];
  segment_ = std::clamp(segment_, 0, int(m.segments.size()) - 1);
  for (size_t s = 0; s < m.segments.size(); ++s) {
    const BedBathingSegment& seg = m.segments[s];
    DmpRolloutOptions ro;
    ro.start = seg.start;
    ro.goal = seg.goal;
    ro.tau = seg.tau_s;
    ro.dt = 0.01;
    Trajectory t = seg.dmp.rollout(ro);
    std::vector<Eigen::Vector3d> path;
    for (Eigen::Index k = 0; k < t.samples(); ++k) path.push_back(t.positions.row(k).head<3>().transpose());
    rollout_paths_.push_back(std::move(path));
    rollout_duration_ += t.times[t.samples() - 1] - t.times[0];
    const WipeSegmentSpec& spec = motions_[size_t(motion_)].segments[s];
    Trajectory d = SegmentDemo(demo_, spec);
    // with alignment, the demo part as the DMP learned it: turned onto the
    // pair and drawn from the segment's start
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    if (align_demo_ && d.samples() > 0) {
      d = RotateTrajectory(d, SegmentAlignment(d, spec.start, spec.goal));
      shift = spec.start.head<3>() - d.positions.row(0).head<3>().transpose();
    }
    std::vector<Eigen::Vector3d> dp;
    for (Eigen::Index k = 0; k < d.samples(); ++k) dp.push_back(d.positions.row(k).head<3>().transpose() + shift);
    demo_paths_.push_back(std::move(dp));
  }
  // basis activations over the phase and the position forcing term over time
  const ForcingTerm& f = m.segments[size_t(segment_)].dmp.position().forcing();
  const int kPts = 120;
  basis_plot_.assign(size_t(std::min(f.basisCount(), 6)), std::vector<float>(kPts));
  forcing_plot_.assign(3, std::vector<float>(kPts));
  Eigen::VectorXd act(std::max(1, f.basisCount())), out(3);
  const double alpha = m.segments[size_t(segment_)].dmp.position().gains().alpha;
  for (int i = 0; i < kPts; ++i) {
    const double progress = double(i) / (kPts - 1), phase = std::exp(-alpha * progress);
    if (f.mode() == ForcingMode::kGaussian && f.basisCount() > 0) {
      f.basisActivations(phase, act);
      for (size_t b = 0; b < basis_plot_.size(); ++b) basis_plot_[b][size_t(i)] = float(act[Eigen::Index(b)]);
    }
    f.evaluate(phase, progress, out);
    for (int d = 0; d < 3; ++d) forcing_plot_[size_t(d)][size_t(i)] = float(out[d]);
  }
}

void DmpPanel::applySettings() {
  settings_.zones = zones_;
  requestPreview();
  if (task() && task()->executor()) {
    BedBathingExecutor* ex = task()->executor();
    ex->settings().compliance = settings_.compliance;
    ex->settings().zones = zones_;
  }
}

void DmpPanel::runEnded(const RunOutcome& outcome) {
  if (!outcome.ok()) return;  // TaskRun posted the failure or the stop
  const BedBathingExecutor* ex = executor();
  std::string line = "DMP run finished";
  if (ex) {
    double max_f = 0;
    for (const MotionMetrics& m : ex->metrics()) max_f = std::max(max_f, m.max_force_N);
    char b[160];
    std::snprintf(b, sizeof b, ": %d motions, max force %.1f N, %d of %d markers wiped", int(ex->metrics().size()),
                  max_f, ex->markers().wiped(), ex->markers().size());
    line += b;
  }
  wb_.post(Message::kInfo, line + (record_live_ ? " (recorded in " + run_.folder() + ")" : ""));
}

int DmpPanel::robotIndex(const Simulation& sim) const {
  const int r = sim.findRobot(sim.scene().desc().workflow.robot);
  return r >= 0 ? r : 0;
}

int DmpPanel::toolLink(const Simulation& sim) const {
  if (sim.numRobots() == 0) return -1;
  const SimRobot& robot = sim.robot(robotIndex(sim));
  const std::string& name = sim.scene().desc().workflow.tool_link;
  return name.empty() ? int(robot.model.links.size()) - 1 : robot.model.linkIndex(name);
}

// Every run goes through the workflow's Task and the one recorder, as
// `teachbench dmp run --out` does: from the scene's initial state, recorded
// with the same streams (into a scratch folder unless "record while running").
void DmpPanel::startRun(bool paused) {
  Simulation* sim = wb_.simulation();
  if (!sim || plan_.empty() || wb_.simulationBusy()) return;
  applySettings();
  TaskRun::Start st;
  st.task = std::make_unique<BedBathingTask>(plan_, settings_);
  st.recorder = BedBathingRecorderOptions(*sim);
  st.folder = record_live_ ? recording_path_ : "";
  st.paused = paused;
  if (!run_.start(std::move(st)) || !record_live_) return;
  setRecordingPath(run_.folder());
  wb_.post(Message::kInfo, "recording the run into " + run_.folder());
}

// Runs the rest of the current run (or a new one) in a background job: the
// job steps the simulation in slices under the workbench's simulation lock,
// so the view keeps drawing the arm as it goes; the recording closes when it
// ends (or is cancelled) at the frame's sync point.
void DmpPanel::runToEnd() {
  if (wb_.simulationBusy()) return;
  if (!run_.active()) startRun(true);
  run_.runToEnd();
}

void DmpPanel::draw() {
  if (wb_.simulation() != bound_) rebind();
  Simulation* sim = wb_.simulation();
  if (!sim || !sim->scene().desc().person.present || motions_.empty()) {
    ImGui::TextWrapped("Open a scene with a person on a bed (File > Open: bed_bathing).");
    return;
  }
  if (dirty_) relearn();
  run_.poll();
  // widgets take 55 % of the width so their labels stay readable in the side panel
  ImGui::PushItemWidth(std::floor(ImGui::GetContentRegionAvail().x * 0.55f));
  drawDmp();
  drawDemo(*sim);
  drawCompliance();
  drawZones();
  updatePreview();
  drawPreview();
  drawRun(*sim);
  ImGui::PopItemWidth();
  handleGizmoDrag();
  handlePainting(*sim);
  drawOverlay();
}

void DmpPanel::drawDemo(Simulation& sim) {
  if (!ImGui::TreeNodeEx("Demonstration", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Text("source: %s (%d samples)", demo_source_.c_str(), int(demo_.trajectory.samples()));
  ImGui::InputText("demo CSV", demo_path_, sizeof demo_path_);
  if (ImGui::Button("Load")) {
    try {
      demo_ = LoadWipeDemo(demo_path_, LoadWipePairs(BundledWipePairsPath()));
      demo_source_ = demo_path_;
      demo_file_ = std::filesystem::absolute(demo_path_).string();
      dirty_ = true;
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Bundled")) {
    have_demo_ = false;
    rebind();
  }
  ImGui::SameLine();
  const int r = robotIndex(sim);
  if (ImGui::Button(demo_recorder_ ? "Stop recording" : "Record demo")) {
    if (!demo_recorder_) {
      wb_.enqueue([this, r] {
        Simulation* s = wb_.simulation();
        const int link = s ? toolLink(*s) : -1;
        if (!s || link < 0 || wb_.simulationBusy()) return;
        run_.stop();
        // the tool's pose every 20 ms of simulated time, sampled by the simulation itself
        demo_recorder_ = std::make_unique<LinkPathRecorder>(*s, r, link, 0.02);
        s->world().setTeachMode(s->robot(r).world_index, true);
        s->control().run();
      });
      wb_.post(Message::kInfo, "recording: drag the tool over the arm, shoulder -> wrist -> shoulder, then Stop");
    } else {
      wb_.enqueue([this] {
        if (Simulation* s = wb_.simulation()) finishDemoRecording(*s);
      });
    }
  }
  remember("record_demo");
  if (demo_recorder_) ImGui::Text("recording: %d samples", demo_recorder_->samples());
  ImGui::TreePop();
}

void DmpPanel::finishDemoRecording(Simulation& sim) {
  if (!demo_recorder_) return;
  const Trajectory path = demo_recorder_->path();
  demo_recorder_.reset();
  sim.world().setTeachMode(sim.robot(robotIndex(sim)).world_index, false);
  WipeDemo d;
  try {
    d = SplitRecordedWipe(path, sim.scene().person());
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
    return;
  }
  demo_ = d;
  const Eigen::Index n = d.trajectory.samples();
  demo_source_ = "recorded (" + std::to_string(n) + " samples)";
  Eigen::MatrixXd table(n, 8);
  table.col(0) = d.trajectory.times;
  table.rightCols(7) = d.trajectory.positions;
  try {
    const std::string path = wb_.outputPath("recorded_demo.csv");
    MakeParentFolders(path);
    WriteCsvAtomic(path, WipeDemoColumns(), table, 12);
    demo_file_ = std::filesystem::absolute(path).string();
    wb_.post(Message::kInfo, "recorded demonstration saved to " + path);
  } catch (const UserError& e) {
    wb_.post(Message::kWarning, e.what());
  }
  dirty_ = true;
}

BedBathingSession DmpPanel::session() const {
  BedBathingSession s;
  s.scene = bound_ ? bound_->scene().desc().source_path : "bed_bathing";
  s.demo_path = demo_file_;
  s.descending = demo_.descending;
  s.ascending = demo_.ascending;
  s.plan.tau_scale = tau_scale_;
  s.plan.dmp.K = K_;
  s.plan.dmp.D = D_;
  s.plan.dmp.bases = bases_;
  s.plan.dmp.width_scale = width_;
  s.plan.dmp.forcing = forcing_ == 0 ? ForcingMode::kGaussian : ForcingMode::kRosLinear;
  s.plan.orientation = orientation_ == 0 ? OrientationMode::kQuaternion : OrientationMode::kComponents;
  s.plan.align_demo = align_demo_;
  s.compliance = settings_.compliance;
  s.motions = motions_;
  s.zones = zones_;
  return s;
}

void DmpPanel::applySession(const BedBathingSession& s) {
  demo_ = LoadSessionDemo(s);
  have_demo_ = true;
  demo_file_ = s.demo_path;
  demo_source_ = s.demo_path.empty() ? "bundled" : s.demo_path;
  tau_scale_ = float(s.plan.tau_scale);
  K_ = float(s.plan.dmp.K);
  D_ = float(s.plan.dmp.D < 0 ? 2.0 * std::sqrt(s.plan.dmp.K) : s.plan.dmp.D);
  bases_ = s.plan.dmp.bases;
  width_ = float(s.plan.dmp.width_scale);
  forcing_ = s.plan.dmp.forcing == ForcingMode::kGaussian ? 0 : 1;
  orientation_ = s.plan.orientation == OrientationMode::kQuaternion ? 0 : 1;
  align_demo_ = s.plan.align_demo;
  settings_.compliance = s.compliance;
  motions_ = s.motions;
  zones_ = s.zones;
  motion_ = segment_ = 0;
  applySettings();
  dirty_ = true;
}

void DmpPanel::saveSelectedDmp(const std::string& path) {
  if (plan_.empty()) ThrowUserError(path, "", "no DMP learned yet (load a demonstration first)");
  const BedBathingMotion& m = plan_[size_t(std::clamp(motion_, 0, int(plan_.size()) - 1))];
  const BedBathingSegment& seg = m.segments[size_t(std::clamp(segment_, 0, int(m.segments.size()) - 1))];
  DmpFile f;
  const std::vector<std::string> columns = WipeDemoColumns();  // t, x, y, z, qw, qx, qy, qz
  f.columns.assign(columns.begin() + 1, columns.end());
  const Eigen::VectorXd& t = demo_.trajectory.times;
  f.demo_dt = t.size() > 1 ? (t[t.size() - 1] - t[0]) / double(t.size() - 1) : 0.0;
  f.model = seg.dmp.withDefaults(seg.start, seg.goal, seg.tau_s);
  MakeParentFolders(path);
  SaveDmpFile(path, f);
  dmp_path_ = path;
  copyTo(dmp_buf_, sizeof dmp_buf_, path);
}

void DmpPanel::saveSession(const std::string& path) {
  MakeParentFolders(path);
  SaveBedBathingSession(path, session());
  session_path_ = path;
  copyTo(session_buf_, sizeof session_buf_, path);
}

void DmpPanel::loadSession(const std::string& path) {
  const BedBathingSession s = LoadBedBathingSession(path);
  applySession(s);
  session_path_ = path;
  copyTo(session_buf_, sizeof session_buf_, path);
  const std::string here = bound_ ? bound_->scene().desc().source_path : "";
  std::string made_for;
  try {
    made_for = ResolveScenePath(s.scene);
  } catch (const UserError&) {
    made_for = s.scene;
  }
  if (!here.empty() && made_for != here)
    wb_.post(Message::kWarning, "the session was made for " + s.scene + "; its start and goal poses may not fit " + here);
}

void DmpPanel::drawDmp() {
  if (!ImGui::TreeNodeEx("DMP", ImGuiTreeNodeFlags_DefaultOpen)) return;
  bool changed = false;
  // the whole panel's state (demo, learning, pairs, compliance, zones) as one file
  if (ImGui::InputText("session", session_buf_, sizeof session_buf_)) session_path_ = session_buf_;
  if (ImGui::Button("Save session")) {
    try {
      saveSession(session_path_);
      wb_.post(Message::kInfo, "saved the DMP session to " + session_path_ + " (teachbench dmp run --session)");
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("save_session");
  ImGui::SameLine();
  if (ImGui::Button("Load session")) {
    try {
      loadSession(session_path_);
      wb_.post(Message::kInfo, "loaded the DMP session " + session_path_);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("load_session");
  if (ImGui::InputText("DMP file", dmp_buf_, sizeof dmp_buf_)) dmp_path_ = dmp_buf_;
  if (ImGui::Button("Save DMP")) {
    try {
      saveSelectedDmp(dmp_path_);
      wb_.post(Message::kInfo, "saved the selected segment's DMP to " + dmp_path_ + " (teachbench dmp rollout)");
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The selected motion segment's learned DMP with its edited start, goal and tau");
  remember("save_dmp");
  changed |= ImGui::SliderFloat("tau (x demo)", &tau_scale_, 0.5f, 4.0f, "%.2f");
  remember("tau");
  changed |= ImGui::SliderFloat("K", &K_, 10.0f, 400.0f, "%.0f");
  remember("K");
  changed |= ImGui::SliderFloat("D", &D_, 0.0f, 60.0f, "%.1f");
  remember("D");
  ImGui::SameLine();
  if (ImGui::SmallButton("2 sqrt(K)")) {
    D_ = 2.0f * std::sqrt(K_);
    changed = true;
  }
  changed |= ImGui::SliderInt("bases", &bases_, 1, 30);
  remember("bases");
  changed |= ImGui::SliderFloat("width", &width_, 0.2f, 4.0f, "%.2f");
  remember("width");
  const char* forcing[] = {"gaussian", "ros (ROS dmp compatible)"};
  changed |= ImGui::Combo("forcing", &forcing_, forcing, 2);
  remember("forcing");
  const char* orient[] = {"quaternion", "components"};
  changed |= ImGui::Combo("orientation", &orientation_, orient, 2);
  changed |= ImGui::Checkbox("turn demo onto start->goal", &align_demo_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Learn each part from the demo rotated onto its start->goal direction\n"
                      "(the forcing term is in world units; off: the thesis's plain split)");
  // motion / segment and their start and goal
  std::vector<const char*> names;
  for (const WipeMotionSpec& m : motions_) names.push_back(m.name.c_str());
  if (ImGui::Combo("motion", &motion_, names.data(), int(names.size()))) {
    segment_ = 0;
    changed = true;
  }
  WipeMotionSpec& m = motions_[size_t(std::clamp(motion_, 0, int(motions_.size()) - 1))];
  if (m.segments.size() > 1) {
    const char* segs[] = {"segment 1 (to the elbow)", "segment 2 (from the elbow)"};
    changed |= ImGui::Combo("segment", &segment_, segs, 2);
  }
  WipeSegmentSpec& seg = m.segments[size_t(std::clamp(segment_, 0, int(m.segments.size()) - 1))];
  float s3[3] = {float(seg.start[0]), float(seg.start[1]), float(seg.start[2])};
  float g3[3] = {float(seg.goal[0]), float(seg.goal[1]), float(seg.goal[2])};
  if (ImGui::DragFloat3("start (m)", s3, 0.001f, -2.0f, 2.0f, "%.3f")) {
    for (int i = 0; i < 3; ++i) seg.start[i] = s3[i];
    changed = true;
  }
  remember("start");
  if (ImGui::DragFloat3("goal (m)", g3, 0.001f, -2.0f, 2.0f, "%.3f")) {
    for (int i = 0; i < 3; ++i) seg.goal[i] = g3[i];
    changed = true;
  }
  remember("goal");
  if (changed) relearn();  // live: the path follows the slider this frame
  ImGui::Text("rollout %.2f s (%d relearns)", rollout_duration_, relearn_count_);
  // the live preview's verdict where the editing happens (details: Physics preview below)
  if (const BedBathingPlanRun* p = preview_result_.get()) {
    std::string forces;
    for (const MotionMetrics& mm : p->motions) {
      char one[32];
      std::snprintf(one, sizeof one, "%s%.1f", forces.empty() ? "" : ", ", mm.max_force_N);
      forces += one;
    }
    const bool over = std::any_of(p->motions.begin(), p->motions.end(), [&](const MotionMetrics& mm) {
      return mm.max_force_N > settings_.compliance.force_limit_N * 1.5;
    });
    // one line whatever arrives (a result between frames never moves the widgets below)
    ImGui::TextColored(over ? ImVec4(1, 0.55f, 0.3f, 1) : ImVec4(0.6f, 0.85f, 0.6f, 1), "preview max F: %s N%s",
                       forces.c_str(), previewPending() ? " ..." : "");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("the live preview's peak force per motion%s", previewPending() ? " (updating)" : "");
  } else if (live_preview_) {
    ImGui::TextDisabled("preview: simulating...");
  }
  if (!basis_plot_.empty() && forcing_ == 0) {
    ImGui::TextUnformatted("basis activations (phase 1 -> 0)");
    std::vector<const std::vector<float>*> s;
    for (const auto& b : basis_plot_) s.push_back(&b);
    PlotMulti("bases_plot", s, 50, NAN, kPlotColours, "phase: 1 at the start, 0 at the goal");
  }
  {
    PlotOptions o;
    o.height = 60;
    o.x_label = "the position forcing term over the segment's time";
    Plot("forcing_plot",
         {{&forcing_plot_[0], kPlotColours[0], "f_x"}, {&forcing_plot_[1], kPlotColours[1], "f_y"},
          {&forcing_plot_[2], kPlotColours[2], "f_z"}},
         o);
  }
  ImGui::TreePop();
}

void DmpPanel::drawCompliance() {
  if (!ImGui::TreeNodeEx("Compliance", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ComplianceSettings& c = settings_.compliance;
  bool changed = false;
  changed |= ImGui::Checkbox("retreat above the limit", &c.retreat);
  changed |= ImGui::Checkbox("approach when no contact", &c.approach);
  float limit = float(c.force_limit_N), retreat = float(c.retreat_step_m * 100), approach = float(c.approach_step_m * 100);
  if (ImGui::SliderFloat("force limit (N)", &limit, 1.0f, 40.0f, "%.1f")) {
    c.force_limit_N = limit;
    changed = true;
  }
  remember("force_limit");
  if (ImGui::SliderFloat("retreat (cm/step)", &retreat, 0.1f, 3.0f, "%.2f")) {
    c.retreat_step_m = retreat / 100.0;
    changed = true;
  }
  if (ImGui::SliderFloat("approach (cm/step)", &approach, 0.1f, 3.0f, "%.2f")) {
    c.approach_step_m = approach / 100.0;
    changed = true;
  }
  if (changed) applySettings();
  ImGui::TreePop();
}

void DmpPanel::drawZones() {
  if (!ImGui::TreeNodeEx("Avoid zones", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Checkbox("paint", &paint_);
  remember("paint");
  ImGui::SameLine();
  ImGui::Checkbox("erase", &erase_);
  remember("erase");
  ImGui::SliderFloat("radius (cm)", &radius_cm_, 1.0f, 12.0f, "%.1f");
  remember("radius");
  ImGui::SliderFloat("strength", &strength_, 0.0f, 1.0f, "%.2f");
  remember("strength");
  int remove = -1;
  for (size_t i = 0; i < zones_.size(); ++i) {
    ImGui::PushID(int(i));
    if (ImGui::SmallButton("x")) remove = int(i);
    ImGui::SameLine();
    ImGui::TextWrapped("%s (%.3f, %.3f, %.3f) r %.1f cm s %.2f", zones_[i].part.c_str(), zones_[i].center.x(),
                       zones_[i].center.y(), zones_[i].center.z(), zones_[i].radius_m * 100, zones_[i].strength);
    ImGui::PopID();
  }
  if (remove >= 0) {
    zones_.erase(zones_.begin() + remove);
    applySettings();
  }
  if (ImGui::InputText("zones file", zones_buf_, sizeof zones_buf_)) zones_path_ = zones_buf_;
  remember("zones_path");
  if (ImGui::Button("Save zones")) {
    try {
      MakeParentFolders(zones_path_);
      SaveAvoidZones(zones_path_, zones_);
      wb_.post(Message::kInfo, "saved " + std::to_string(zones_.size()) + " zones to " + zones_path_);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("save_zones");
  ImGui::SameLine();
  if (ImGui::Button("Load zones")) {
    try {
      zones_ = LoadAvoidZones(zones_path_);
      applySettings();
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("load_zones");
  ImGui::SameLine();
  if (ImGui::Button("Clear")) {
    zones_.clear();
    applySettings();
  }
  ImGui::TreePop();
}

Eigen::Vector3d DmpPanel::segmentStart(int segment) const {
  const WipeMotionSpec& m = motions_[size_t(std::clamp(motion_, 0, int(motions_.size()) - 1))];
  return m.segments[size_t(segment)].start.head<3>();
}

Eigen::Vector3d DmpPanel::segmentGoal(int segment) const {
  const WipeMotionSpec& m = motions_[size_t(std::clamp(motion_, 0, int(motions_.size()) - 1))];
  return m.segments[size_t(segment)].goal.head<3>();
}

// Start (green) and goal (red) crosses can be dragged in the 3D view: the
// point moves in the plane through it that faces the camera, and the rollout
// follows live.
void DmpPanel::handleGizmoDrag() {
  if (paint_ || motions_.empty()) {
    gizmos_.release();
    return;
  }
  WipeMotionSpec& m = motions_[size_t(std::clamp(motion_, 0, int(motions_.size()) - 1))];
  std::vector<Eigen::Vector3d> points;
  std::vector<std::string> tips;
  for (const WipeSegmentSpec& seg : m.segments) {
    points.push_back(seg.start.head<3>());
    points.push_back(seg.goal.head<3>());
    tips.push_back("drag the start of " + m.name);
    tips.push_back("drag the goal of " + m.name);
  }
  int which = -1;
  Eigen::Vector3d p;
  if (!gizmos_.update(wb_, points, tips, &which, &p)) return;
  WipeSegmentSpec& seg = m.segments[size_t(which / 2)];
  (which % 2 == 0 ? seg.start : seg.goal).head<3>() = p;
  relearn();
}

void DmpPanel::handlePainting(Simulation& sim) {
  if (!paint_) {
    brush_.endStroke();
    return;
  }
  const double radius = radius_cm_ / 100.0;
  BrushHit hit;
  // erase wherever the brush is; paint a new disc every half radius along a stroke
  if (!brush_.update(wb_, sim, kPersonGroup, erase_ ? 0.0 : radius / 2, &hit)) return;
  if (erase_) {
    const size_t before = zones_.size();
    zones_.erase(std::remove_if(zones_.begin(), zones_.end(),
                                [&](const AvoidZone& z) { return (z.center - hit.point).norm() < radius + z.radius_m; }),
                 zones_.end());
    if (zones_.size() != before) applySettings();
    return;
  }
  AvoidZone z;
  z.part = hit.part;
  z.center = hit.point;
  z.normal = hit.normal;
  z.radius_m = radius;
  z.strength = strength_;
  zones_.push_back(z);
  applySettings();
}

// ---- the live preview ------------------------------------------------------------

// The preview is a workbench job (the status bar shows it, with Cancel): a
// newer edit cancels the running one, which stops at its next step and whose
// end is then ignored; the newest's end, at a frame's sync point, shows it.
void DmpPanel::updatePreview() {
  Simulation* sim = wb_.simulation();
  // an edit in progress (a slider or gizmo held) waits for the release
  const bool editing = ImGui::GetCurrentContext() && ImGui::IsMouseDown(ImGuiMouseButton_Left);
  if (!live_preview_ || !sim || plan_.empty() || preview_wanted_ == preview_started_ || editing) return;
  if (preview_job_) preview_job_->cancel();  // outdated
  preview_started_ = preview_wanted_;
  auto out = std::make_shared<BedBathingPlanRun>();
  SceneDesc desc = sim->scene().desc();
  BedBathingPlan plan = plan_;
  BedBathingSettings settings = settings_;
  settings.zones = zones_;
  preview_job_ = &wb_.startJob(
      "DMP preview",
      [out, desc = std::move(desc), plan = std::move(plan), settings = std::move(settings)](Job::Context& ctx) {
        // the Job's own cancel flag stops the run between steps
        *out = RunBedBathingPlan(desc, plan, settings, BedBathingPhysics::kPreview, ctx.cancelFlag());
      },
      [this, out, generation = preview_started_](Job& job) {
        if (&job == preview_job_) preview_job_ = nullptr;
        // an error is posted by the workbench; a cancelled or outdated run shows nothing
        if (!job.error().empty() || job.cancelRequested() || out->outcome.status == RunStatus::kCancelled ||
            generation != preview_started_)
          return;
        preview_result_ = out;
        ++preview_runs_;
        preview_force_.clear();
        for (const BedBathingSample& x : preview_result_->samples)
          if (x.motion >= 0) preview_force_.push_back(float(x.force_N));
      });
}

void DmpPanel::waitForPreview() {
  for (int i = 0; i < 3 && previewPending(); ++i) {
    if (preview_job_) wb_.waitForJobs();
    updatePreview();
  }
}

void DmpPanel::drawPreview() {
  if (!ImGui::TreeNodeEx("Physics preview", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Checkbox("live preview", &live_preview_);
  remember("live_preview");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("After each edit, re-simulate all four motions with the arm's links kinematic (at\n"
                      "the IK solution) and the tool carried by a shadow of the servoed arm against the\n"
                      "soft skin: max and mean forces within 15 %% (or 1 N) of the full physics, about\n"
                      "twice as fast. Run uses the full physics.");
  if (preview_job_) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "simulating...");
  }
  // a fixed height, so a result arriving between frames never moves the
  // widgets below under the mouse
  const float line = ImGui::GetTextLineHeightWithSpacing();
  ImGui::BeginChild("preview_box", ImVec2(0, 9.5f * line + 56), false, ImGuiWindowFlags_NoScrollbar);
  const BedBathingPlanRun* r = preview_result_.get();
  if (!r) {
    ImGui::TextDisabled(live_preview_ ? "no preview yet" : "off");
    ImGui::EndChild();
    ImGui::TreePop();
    return;
  }
  ImGui::Text("%.1f s simulated in %.0f ms (%.0fx real time)", r->sim_time_s, r->wall_time_s * 1e3,
              r->wall_time_s > 0 ? r->sim_time_s / r->wall_time_s : 0.0);
  ImGui::Text("markers %d/%d  reward %.2f", r->markers_wiped, r->markers_total, r->cumulative_reward);
  if (!r->outcome.ok()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "failed: %s", r->outcome.reason().c_str());
  ImGui::Text("preview force on the person (N), limit %.1f N", settings_.compliance.force_limit_N);
  PlotMulti("preview_force_plot", {&preview_force_}, 50, float(settings_.compliance.force_limit_N));
  if (!r->motions.empty() &&
      ImGui::BeginTable("preview_metrics", 1 + int(r->motions.size()),
                        ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch, 1.6f);
    for (const MotionMetrics& m : r->motions)
      ImGui::TableSetupColumn(shortMotionName(m.name).c_str(), ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableHeadersRow();
    const auto row = [&](const char* label, double MotionMetrics::*field, const char* format) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(label);
      for (const MotionMetrics& m : r->motions) {
        ImGui::TableNextColumn();
        ImGui::Text(format, m.*field);
      }
    };
    row("mean F (N)", &MotionMetrics::mean_force_N, "%.2f");
    row("max F (N)", &MotionMetrics::max_force_N, "%.2f");
    row("wiped (%)", &MotionMetrics::wiped_percent, "%.1f");
    row("reward", &MotionMetrics::reward, "%.1f");
    ImGui::EndTable();
  }
  ImGui::EndChild();
  ImGui::TreePop();
}

void DmpPanel::drawRun(Simulation& sim) {
  if (!ImGui::TreeNodeEx("Run", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (ImGui::Button("Run")) wb_.enqueue([this] { startRun(false); });
  remember("run");
  ImGui::SameLine();
  ImGui::BeginDisabled(!run_.pauseEnabled());
  if (ImGui::Button(run_.pauseLabel())) wb_.enqueue([this] { run_.togglePause(); });
  ImGui::EndDisabled();
  remember("pause");
  ImGui::SameLine();
  if (ImGui::Button("Step")) wb_.enqueue([this] {
      if (wb_.simulationBusy()) return;
      if (!run_.active()) startRun(true);
      run_.step(executor() ? executor()->controlEverySteps() : 10);  // one control step
    });
  remember("step");
  ImGui::SameLine();
  if (ImGui::Button("Reset")) wb_.enqueue([this] {
      if (wb_.simulationBusy()) return;
      run_.stop();
      if (Simulation* s = wb_.simulation()) s->reset();
    });
  remember("reset");
  ImGui::SameLine();
  if (ImGui::Button("Run to end")) wb_.enqueue([this] { runToEnd(); });
  remember("run_to_end");
  if (ImGui::InputText("recording", recording_buf_, sizeof recording_buf_)) recording_path_ = recording_buf_;
  ImGui::Checkbox("record while running", &record_live_);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Stream each run into a new folder (the path above, then _2, _3, ...);\n"
                      "a crash keeps everything up to the last half second");
  remember("record_live");
  if (!executor()) {
    ImGui::TextDisabled("%s", run_.stateLine().c_str());
    ImGui::TreePop();
    return;
  }
  const BedBathingExecutor& ex = *executor();
  if (run_.background()) ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "%s", run_.stateLine().c_str());
  else ImGui::TextDisabled("%s", run_.stateLine().c_str());
  ImGui::Text("%s%s%s  t %.2f s / ~%.1f s", bedBathingPhaseName(ex.phase()), ex.currentMotion() >= 0 ? ": " : "",
              ex.currentMotion() >= 0 ? ex.plan()[size_t(ex.currentMotion())].name.c_str() : "", sim.world().time(),
              ex.plannedDuration());
  ImGui::Text("markers %d/%d  reward %.2f", ex.markers().wiped(), ex.markers().size(), ex.cumulativeReward());
  ImGui::Text("max force between motions %.1f N", ex.maxForceBetweenMotions());
  if (!ex.failure().empty()) ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "failed: %s", ex.failure().c_str());
  // plots over the motions' control steps (last 20 s)
  plot_force_.clear();
  plot_speed_.clear();
  plot_reward_.clear();
  const auto& samples = ex.samples();
  const size_t first = samples.size() > 2000 ? samples.size() - 2000 : 0;
  for (size_t i = first; i < samples.size(); ++i) {
    if (samples[i].motion < 0) continue;
    plot_force_.push_back(float(samples[i].force_N));
    plot_speed_.push_back(float(samples[i].speed_m_s * 100));
  }
  for (const BedBathingTaskStep& t : ex.taskSteps()) plot_reward_.push_back(float(t.terms.total));
  ImGui::Text("force on the person (N), limit %.1f N", ex.settings().compliance.force_limit_N);
  PlotMulti("force_plot", {&plot_force_}, 60, float(ex.settings().compliance.force_limit_N), kPlotColours,
            "control steps of the motions (the last 20 s)");
  ImGui::TextUnformatted("tool speed (cm/s)");
  PlotMulti("speed_plot", {&plot_speed_}, 40);
  ImGui::TextUnformatted("reward per task step (10 Hz)");
  {
    PlotOptions o;
    o.height = 40;
    Plot("reward_plot", {{&plot_reward_, kPlotColours[2], nullptr}}, o);
  }
  // the thesis's table (Tables 4-6 layout: a row per feature, a column per motion)
  const auto& mm = ex.metrics();
  if (!mm.empty() &&
      ImGui::BeginTable("metrics", 1 + int(mm.size()), ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch, 1.6f);
    for (const MotionMetrics& m : mm)
      ImGui::TableSetupColumn(shortMotionName(m.name).c_str(), ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableHeadersRow();
    struct Row {
      const char* label;
      double MotionMetrics::*field;
      const char* format;
    };
    const Row rows[] = {{"mean F (N)", &MotionMetrics::mean_force_N, "%.2f"},
                        {"max F (N)", &MotionMetrics::max_force_N, "%.2f"},
                        {"speed (cm/s)", &MotionMetrics::mean_speed_cm_s, "%.2f"},
                        {"reward", &MotionMetrics::reward, "%.1f"},
                        {"cumulative", &MotionMetrics::cumulative_reward, "%.1f"},
                        {"wiped (%)", &MotionMetrics::wiped_percent, "%.1f"},
                        {"zone F (N)", &MotionMetrics::zone_max_force_N, "%.2f"}};
    for (const Row& r : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(r.label);
      for (const MotionMetrics& m : mm) {
        ImGui::TableNextColumn();
        ImGui::Text(r.format, m.*(r.field));
      }
    }
    ImGui::EndTable();
  }
  const bool ended = run_.state() == TaskRun::State::kEnded;
  if (!ended) ImGui::BeginDisabled();
  if (ImGui::Button("Save recording")) {
    // the run's own recording (the one recorder's), copied where the user wants it
    try {
      run_.saveCopy(recording_path_);
      wb_.post(Message::kInfo, "saved the run to " + recording_path_);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  if (!ended) ImGui::EndDisabled();
  remember("save_recording");
  const char* formats[] = {"csv", "hdf5", "json"};
  ImGui::Combo("format", &export_format_, formats, 3);
  ImGui::InputText("export to", export_buf_, sizeof export_buf_);
  if (ImGui::Button("Export")) {
    try {
      ExportOptions eo;
      eo.overwrite = true;
      MakeParentFolders(export_buf_);
      ExportRecordings(std::vector<std::string>{recording_path_}, ParseExportFormat(formats[export_format_]),
                       export_buf_, eo);
      wb_.post(Message::kInfo, std::string("exported to ") + export_buf_);
    } catch (const UserError& e) {
      wb_.post(Message::kError, e.what());
    }
  }
  remember("export");
  ImGui::TreePop();
}

void DmpPanel::drawOverlay() {
  DrawList& dl = wb_.overlay();
  const Eigen::Vector4f demo_col(0.55f, 0.6f, 0.7f, 1), roll_col(1.0f, 0.6f, 0.1f, 1);
  for (const auto& p : demo_paths_)
    for (size_t i = 1; i < p.size(); ++i) dl.lines.push_back({f3(p[i - 1]), f3(p[i]), demo_col});
  for (const auto& p : rollout_paths_)
    for (size_t i = 1; i < p.size(); ++i) dl.overlay_lines.push_back({f3(p[i - 1]), f3(p[i]), roll_col});
  // start (green) and goal (red) gizmos of the selected motion's segments
  if (motion_ >= 0 && motion_ < int(motions_.size()))
    for (const WipeSegmentSpec& s : motions_[size_t(motion_)].segments) {
      AddCross(dl, s.start.head<3>(), 0.02, Eigen::Vector4f(0.2f, 0.9f, 0.3f, 1));
      AddCross(dl, s.goal.head<3>(), 0.02, Eigen::Vector4f(0.95f, 0.25f, 0.2f, 1));
    }
  for (const AvoidZone& z : zones_) AddRing(dl, z.center, z.normal, z.radius_m, Eigen::Vector4f(0.9f, 0.2f, 0.6f, 1));
  if (executor()) {
    const auto& s = executor()->samples();
    const size_t first = s.size() > 1500 ? s.size() - 1500 : 1;
    for (size_t i = first; i < s.size(); ++i)
      if (s[i].motion >= 0 && s[i - 1].motion == s[i].motion)
        dl.overlay_lines.push_back({f3(s[i - 1].actual), f3(s[i].actual), Eigen::Vector4f(0.2f, 0.85f, 0.9f, 1)});
  }
}

std::unique_ptr<Panel> MakeDmpPanel(Workbench& workbench) { return std::make_unique<DmpPanel>(workbench); }

}  // namespace tb
