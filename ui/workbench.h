// The GUI shell: menu bar, 3D view, side panel area and status bar, drawn with
// Dear ImGui over the renderer. The same object runs in a GLFW window and
// headless under EGL; a platform hands it one InputFrame per frame. Panels
// only record what the user asked for; `frame()` applies those commands at one
// sync point after the UI is drawn.
#pragma once

#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/runner/job.h"
#include "engine/scene/camera.h"
#include "engine/scene/draw_list.h"
#include "engine/scene/scene_runtime.h"
#include "engine/scene/simulation.h"
#include "ui/gui_settings.h"
#include "ui/image.h"
#include "ui/input.h"
#include "ui/renderer.h"
#include "ui/widgets/ui_rect.h"

namespace tb {

struct Message {
  enum Level { kInfo, kWarning, kError } level = kInfo;
  std::string text;
  double time = 0;  // wall seconds since start
};

// A tab of the side panel: the shell's (Robot, Recording) or a workflow's
// ("DMP", "Teach", "AMI").
class Panel {
 public:
  virtual ~Panel() = default;
  virtual const char* title() const = 0;  // the tab's label
  virtual void draw() = 0;
  // The scene workflow type (SceneDesc::workflow.type: "bed_bathing",
  // "teachme", "ami") whose scenes open this tab; "" for shell panels.
  virtual const char* workflow() const { return ""; }
  bool visible = true;
};

class Workbench {
 public:
  struct Options {
    std::string scene_path;      // empty: start with no scene
    std::string config_dir;      // settings.json lives here (gui_settings.h); empty: $XDG_CONFIG_HOME/teachbench
    bool load_fonts = true;
  };
  // Needs a current GL 3.3 context.
  explicit Workbench(const Options& options);
  ~Workbench();
  Workbench(const Workbench&) = delete;
  Workbench& operator=(const Workbench&) = delete;

  // Draws one frame into the bound framebuffer. Returns false once the user quit.
  bool frame(const InputFrame& input);

  // Loads a scene; on failure keeps the current one and shows the error. Returns success.
  bool openScene(const std::string& path);
  void saveScreenshot(const std::string& path);  // taken at the end of the next frame
  void post(Message::Level level, const std::string& text);
  void addPanel(std::unique_ptr<Panel> panel);
  // The panel whose tab is `title` (null when none).
  Panel* panel(const std::string& title) const;
  // Runs `command` at the frame's sync point (after the UI is drawn, before
  // stepping). A command that throws is reported (a UserError as its message,
  // anything else as an internal error) and the GUI goes on.
  void enqueue(std::function<void()> command) { commands_.push_back(std::move(command)); }
  // Called after a new scene is opened (panels rebind to the new simulation).
  void onSceneOpened(std::function<void()> callback) { scene_callbacks_.push_back(std::move(callback)); }
  // Background jobs (engine/runner/job.h). `on_done` runs at a frame's sync
  // point once the work returned (also after a cancel). A job that steps the
  // simulation passes uses_simulation: the workbench then stops its own
  // stepping while it runs, and the work holds simulationMutex() whenever it
  // touches the simulation (the frame holds it while panels draw and the
  // draw list is built, not while the GPU renders). Opening another scene
  // cancels and finishes such jobs first.
  Job& startJob(const std::string& name, Job::Work work, std::function<void(Job&)> on_done,
                bool uses_simulation = false);
  std::mutex& simulationMutex() { return sim_mutex_; }
  bool simulationBusy() const;
  // True while the workbench is being destroyed (jobs' on_done then only tidy up).
  bool closing() const { return closing_; }
  // The left button was pressed while a menu or popup was open (the press
  // closed it): tools in the 3D view ignore that press until it is released.
  bool pressClosedPopup() const { return press_closed_popup_; }
  int jobCount() const { return int(jobs_.size()); }
  // Waits for every job and applies their results (tests, scripts, quitting).
  void waitForJobs();
  // The tab shown in the side panel ("Scene", or a panel's title).
  const std::string& selectedTab() const { return selected_tab_; }
  void selectTab(const std::string& title) { select_tab_ = title; }
  // Extra lines and items panels want drawn in the 3D view this frame.
  DrawList& overlay() { return overlay_; }
  const std::string& configDir() const { return options_.config_dir; }
  // Where the panels' default outputs go (models, teaching sessions,
  // recordings, exports): the folder picked in the Scene tab, else
  // DefaultOutputDir(); outputPath("x") is a path in it. Remembered.
  std::string outputDir() const;
  std::string outputPath(const std::string& name) const;
  void setOutputDir(const std::string& dir);
  // A panel's remembered value ("teach.models"), `fallback` when none;
  // setSetting saves the settings file at once.
  std::string setting(const std::string& key, const std::string& fallback = "") const;
  void setSetting(const std::string& key, const std::string& value);
  const GuiSettings& settings() const { return settings_; }
  // Saves the window layout and the rest of the settings (also done by the destructor).
  void saveSettings();

  // The shell's named widgets of the last frame, for tests: "open_path",
  // "open_<scene>" (a bundled scene in the open dialog), "open_button",
  // "job_cancel", "job_label", "output_dir", "set_output_dir", "pause" (the
  // Scene tab's simulation buttons: "pause", "step", "reset"), "stepper" (the
  // status bar's stepper), "stepper_choice" and, while its list is open,
  // "stepper_auto", "stepper_joint_space", "stepper_ode".
  UiRect shellItem(const std::string& name) const { return shell_rects_.find(name); }
  void openDialog() { show_open_dialog_ = true; }
  // The message the status bar shows now (null when none is fresh).
  const Message* statusMessage() const;

  // camera presets: "front", "side", "top", "iso", "frame"
  void cameraPreset(const std::string& name);

  // state for tests and scripts
  OrbitCamera& camera() { return camera_; }
  const SceneRuntime* scene() const { return sim_ ? &sim_->scene() : nullptr; }
  Simulation* simulation() { return sim_.get(); }
  bool showContacts() const { return show_contacts_; }
  const std::deque<Message>& messages() const { return messages_; }
  const std::vector<std::string>& recentFiles() const { return settings_.recent_scenes; }
  const std::string& openMenu() const { return open_menu_; }   // menu open this frame ("" none)
  int selectedPick() const { return selected_pick_; }
  int hoveredPick() const { return hovered_pick_; }
  bool sidePanelVisible() const { return show_side_panel_; }
  // The 3D view rectangle in logical pixels (x, y from top-left, w, h).
  void viewRect(double* x, double* y, double* w, double* h) const;
  const DrawList& drawList() const { return draw_list_; }
  Renderer& renderer() { return *renderer_; }
  RenderSettings& renderSettings() { return render_settings_; }

 private:
  void feedImGui(const InputFrame& in);
  void drawMenuBar();
  void drawSidePanel();
  void drawStatusBar();
  void drawOpenDialog();
  void drawErrorPopup();
  void drawScenePanel();
  void drawSimulationPanel();
  void drawJobs(float x, float width);
  void finishJobs(bool simulation_only, bool wait);
  bool dragPlaneHit(const InputFrame& in, Eigen::Vector3d* p) const;
  void handleViewInput(const InputFrame& in);
  void buildDrawList();
  void pushRecent(const std::string& path);
  // Runs one queued command, a job's on_done or a panel's draw, reporting
  // what it throws (`what` names it in the message).
  void runGuarded(const char* what, const std::function<void()>& work);
  void reportInternalError(const std::string& where, const std::string& what);
  void drawGuarded(const char* title, const std::function<void()>& body);

  Options options_;
  std::unique_ptr<Renderer> renderer_;
  RenderSettings render_settings_;
  std::unique_ptr<Simulation> sim_;
  OrbitCamera camera_;
  DrawList draw_list_;
  std::vector<std::unique_ptr<Panel>> panels_;
  std::vector<std::function<void()>> commands_;
  std::vector<std::function<void()>> scene_callbacks_;
  DrawList overlay_;  // applied after the UI is drawn
  std::deque<Message> messages_;
  GuiSettings settings_;
  ItemRects shell_rects_;
  bool settings_unreadable_ = false;  // settings.json failed to load: kept aside at the first save
  std::string last_draw_error_;
  std::string said_stepper_note_;  // the stepper note last posted
  char output_dir_buf_[1024] = {};
  std::string pending_screenshot_;
  std::string open_menu_;
  bool quit_ = false;
  bool closing_ = false;
  bool popup_was_open_ = false, press_closed_popup_ = false;
  bool show_side_panel_ = true, show_status_bar_ = true, show_open_dialog_ = false;
  bool show_error_popup_ = false, show_about_ = false;
  std::string error_popup_text_;
  char open_path_buf_[1024] = {};
  char screenshot_path_buf_[1024] = "teachbench_screenshot.png";
  int selected_pick_ = -1, hovered_pick_ = -1;
  double wall_time_ = 0;
  // 3D-view mouse gesture state
  bool prev_down_[3] = {false, false, false};
  double press_x_ = 0, press_y_ = 0, last_x_ = 0, last_y_ = 0;
  bool dragging_view_ = false;
  bool dragging_link_ = false;
  Eigen::Vector3d drag_plane_point_ = Eigen::Vector3d::Zero();
  bool show_contacts_ = true;
  struct RunningJob {
    std::unique_ptr<Job> job;
    std::function<void(Job&)> on_done;
    bool uses_simulation = false;
  };
  std::vector<RunningJob> jobs_;
  std::mutex sim_mutex_;
  std::unique_lock<std::mutex>* frame_lock_ = nullptr;  // the frame's hold on sim_mutex_, when it has one
  std::string selected_tab_ = "Scene", select_tab_;
  int window_w_ = 1280, window_h_ = 720, fb_w_ = 1280, fb_h_ = 720;
  void* imgui_ = nullptr;  // ImGuiContext, kept opaque here
};

}  // namespace tb
