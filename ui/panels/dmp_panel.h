// The "DMP" tab, bed bathing (RL for Robotic Assisted Tasks, n.d., §4-5): load or record a wipe
// demonstration, learn DMPs and edit them with the 3D path updating live, set
// the compliance, paint avoid zones on the person, run the four bed-bathing
// motions (the workflow's Task through the one runner and recorder: the same
// recording as `teachbench dmp run`), watch force / speed / reward plots and
// the thesis's metrics table, and save the run as a recording or export it.
// "Run to end" runs in a background job; the GUI keeps drawing. While the DMP,
// the compliance or the zones are edited, a live physics preview re-simulates
// the whole four-motion run in the preview physics (kinematic arm, spring
// wrist: BedBathingPhysics::kPreview) in a background job once the mouse is
// released, and shows its metrics and force plot; "Run" runs the full physics.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/runner/job.h"
#include "engine/runner/link_path_recorder.h"
#include "engine/runner/runner.h"
#include "engine/workflows/bed_bathing/session.h"
#include "engine/workflows/bed_bathing/task.h"
#include "ui/panels/task_run.h"
#include "ui/widgets/brush.h"
#include "ui/widgets/gizmo.h"
#include "ui/widgets/ui_rect.h"
#include "ui/workbench.h"

namespace tb {

class DmpPanel : public Panel {
 public:
  explicit DmpPanel(Workbench& wb);
  ~DmpPanel() override;
  const char* title() const override { return "DMP"; }
  const char* workflow() const override { return "bed_bathing"; }
  void draw() override;

  // For tests and scripts: named widgets of the last frame ("tau", "K", "D",
  // "bases", "width", "forcing", "paint", "erase", "radius", "strength",
  // "zones_path", "save_zones", "load_zones", "run", "pause", "step", "reset",
  // "run_to_end", "record_demo", "record_live", "save_recording", "export",
  // "save_session", "load_session", "save_dmp");
  // invalid if not drawn.
  UiRect itemRect(const std::string& name) const;
  double tauScale() const { return tau_scale_; }
  // Planned duration (s) of the selected motion's rollout (all its segments).
  double rolloutDuration() const { return rollout_duration_; }
  int relearnCount() const { return relearn_count_; }
  const std::vector<AvoidZone>& zones() const { return zones_; }
  std::string zonesPath() const { return zones_path_; }
  void setZonesPath(const std::string& path);
  void clearZones() {
    zones_.clear();
    applySettings();
  }
  // Where "Save recording" writes and "Export" reads; with "record while
  // running" on, the folder the last run streamed into.
  std::string recordingPath() const { return recording_path_; }
  bool recordingLive() const { return run_.active() && record_live_; }
  // The folder the current (or last) run recorded into.
  std::string runRecording() const { return run_.folder(); }
  const TaskRun& run() const { return run_; }
  void setRecordingPath(const std::string& path);
  bool painting() const { return paint_; }
  // The panel's state as a session file (bed_bathing_session.h) and back;
  // load throws UserError for a bad file and keeps the current state.
  BedBathingSession session() const;
  void saveSession(const std::string& path);
  // The selected motion segment's DMP with its edited start, goal and tau as a
  // DMP file (dmp_io.h), for `teachbench dmp rollout`. Throws UserError.
  void saveSelectedDmp(const std::string& path);
  void loadSession(const std::string& path);
  std::string sessionPath() const { return session_path_; }
  // Start and goal positions (m, world) of a segment of the selected motion.
  Eigen::Vector3d segmentStart(int segment) const;
  Eigen::Vector3d segmentGoal(int segment) const;
  int gizmoDragging() const { return gizmos_.dragging() < 0 ? -1 : gizmos_.dragging() % 2; }  // -1 none, 0 start, 1 goal
  const BedBathingExecutor* executor() const { return task() ? task()->executor() : nullptr; }
  bool runningInBackground() const { return run_.background(); }
  int backgroundRuns() const { return run_.backgroundRuns(); }  // "Run to end" jobs started
  const BedBathingPlan& plan() const { return plan_; }
  // The live preview: on by default; previewRuns() counts the runs that
  // finished, previewResult() is the last one (null before the first).
  void setLivePreview(bool on) { live_preview_ = on; }
  bool previewPending() const { return preview_job_ != nullptr || preview_wanted_ != preview_started_; }
  int previewRuns() const { return preview_runs_; }
  const BedBathingPlanRun* previewResult() const { return preview_result_.get(); }
  // Blocks until the running preview (if any) finished and was taken in.
  void waitForPreview();

 private:
  void rebind();
  void applySession(const BedBathingSession& session);
  BedBathingTask* task() { return static_cast<BedBathingTask*>(run_.task()); }
  const BedBathingTask* task() const { return static_cast<const BedBathingTask*>(run_.task()); }
  void runToEnd();        // in a background job
  void runEnded(const RunOutcome& outcome);
  void relearn();
  void drawDemo(Simulation& sim);
  void drawDmp();
  void drawCompliance();
  void drawZones();
  void drawRun(Simulation& sim);
  void drawOverlay();
  void handlePainting(Simulation& sim);
  void handleGizmoDrag();
  void startRun(bool paused);
  void applySettings();
  void finishDemoRecording(Simulation& sim);
  int robotIndex(const Simulation& sim) const;  // the scene's workflow robot
  int toolLink(const Simulation& sim) const;
  void remember(const std::string& name);
  void requestPreview() { ++preview_wanted_; }
  void updatePreview();  // starts a wanted preview (a workbench job) when no edit is in progress
  void drawPreview();

  Workbench& wb_;
  Simulation* bound_ = nullptr;
  ItemRects rects_;

  // demonstration and motions
  WipeDemo demo_;
  bool have_demo_ = false;
  std::string demo_source_ = "bundled";
  std::string demo_file_;  // "" bundled, else the demo CSV (absolute)
  std::string session_path_ = "dmp_session.json";
  char session_buf_[512] = "dmp_session.json";
  std::string dmp_path_ = "dmp.json";
  char dmp_buf_[512] = "dmp.json";
  char demo_path_[512] = "";
  std::unique_ptr<LinkPathRecorder> demo_recorder_;
  std::vector<WipeMotionSpec> motions_;
  int motion_ = 0, segment_ = 0;

  // DMP parameters (the thesis's defaults)
  float tau_scale_ = 2.0f, K_ = 100.0f, D_ = 20.0f, width_ = 1.0f;
  int bases_ = 4, forcing_ = 0, orientation_ = 0;
  bool align_demo_ = true;
  bool dirty_ = true;
  int relearn_count_ = 0;
  BedBathingPlan plan_;
  std::vector<std::vector<Eigen::Vector3d>> rollout_paths_, demo_paths_;  // per segment of the selected motion
  double rollout_duration_ = 0;
  std::vector<std::vector<float>> basis_plot_, forcing_plot_;

  // compliance, zones, run
  BedBathingSettings settings_;
  std::vector<AvoidZone> zones_;
  bool paint_ = false, erase_ = false;
  PointGizmos gizmos_;  // start/goal crosses of the selected motion's segments: 2 k start, 2 k + 1 goal
  SurfaceBrush brush_;
  float radius_cm_ = 3.0f, strength_ = 1.0f;
  std::string zones_path_ = "avoid_zones.json";
  char zones_buf_[512] = "avoid_zones.json";
  // the run (a BedBathingTask on the scene's simulation); every run is
  // recorded: into a scratch folder, or with "record while running" into a
  // new folder (recording_path_, then _2, _3, ...)
  TaskRun run_;
  bool record_live_ = false;
  std::string recording_path_ = "dmp_run_recording";
  char recording_buf_[512] = "dmp_run_recording";
  char export_buf_[512] = "dmp_run_export.h5";
  int export_format_ = 1;
  std::vector<float> plot_force_, plot_speed_, plot_reward_;
  // the live preview
  bool live_preview_ = true;
  int preview_wanted_ = 0, preview_started_ = 0, preview_runs_ = 0;
  Job* preview_job_ = nullptr;  // the newest preview's workbench job while it runs
  std::shared_ptr<const BedBathingPlanRun> preview_result_;
  std::vector<float> preview_force_;
};

}  // namespace tb
