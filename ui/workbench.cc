#include "ui/workbench.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include <imgui.h>
#include <imgui_internal.h>
#include <backends/imgui_impl_opengl3.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "ui/gl.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
constexpr float kSidePanelWidth = 400.0f;
constexpr int kRecentMax = 8;

void ApplyStyle() {
  ImGuiStyle& s = ImGui::GetStyle();
  ImGui::StyleColorsDark();
  s.WindowRounding = 4;
  s.FrameRounding = 3;
  s.GrabRounding = 3;
  s.WindowBorderSize = 0;
  s.FramePadding = ImVec2(6, 4);
  s.ItemSpacing = ImVec2(8, 6);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.12f, 0.13f, 0.15f, 0.96f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.16f, 0.17f, 0.20f, 1.0f);
  c[ImGuiCol_Header] = ImVec4(0.22f, 0.36f, 0.52f, 0.8f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.28f, 0.44f, 0.62f, 0.9f);
  c[ImGuiCol_Button] = ImVec4(0.22f, 0.36f, 0.52f, 0.8f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.30f, 0.46f, 0.64f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.20f, 0.22f, 0.26f, 1.0f);
}

// The status bar's height: one framed widget with the window's padding.
float StatusBarHeight() { return ImGui::GetFrameHeight() + 8.0f; }

// How long the status bar shows a message (wall seconds): the Messages list
// in the Scene tab keeps them all.
double StatusSeconds(Message::Level level) { return level == Message::kInfo ? 8.0 : 20.0; }

// Fits `text` into `width` px, ending in "..." when it has to be cut.
std::string FitText(const std::string& text, float width) {
  if (ImGui::CalcTextSize(text.c_str()).x <= width) return text;
  std::string t = text;
  while (!t.empty() && ImGui::CalcTextSize((t + "...").c_str()).x > width) t.pop_back();
  return t + "...";
}

}  // namespace

Workbench::Workbench(const Options& options) : options_(options) {
  if (options_.config_dir.empty()) options_.config_dir = DefaultConfigDir();
  IMGUI_CHECKVERSION();
  ImGuiContext* ctx = ImGui::CreateContext();
  imgui_ = ctx;
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layout is fixed; no stray imgui.ini in the user's folder
  io.BackendPlatformName = "teachbench";
  io.KeyMap[ImGuiKey_Tab] = kKeyTab;
  io.KeyMap[ImGuiKey_LeftArrow] = kKeyLeft;
  io.KeyMap[ImGuiKey_RightArrow] = kKeyRight;
  io.KeyMap[ImGuiKey_UpArrow] = kKeyUp;
  io.KeyMap[ImGuiKey_DownArrow] = kKeyDown;
  io.KeyMap[ImGuiKey_PageUp] = kKeyPageUp;
  io.KeyMap[ImGuiKey_PageDown] = kKeyPageDown;
  io.KeyMap[ImGuiKey_Home] = kKeyHome;
  io.KeyMap[ImGuiKey_End] = kKeyEnd;
  io.KeyMap[ImGuiKey_Insert] = kKeyInsert;
  io.KeyMap[ImGuiKey_Delete] = kKeyDelete;
  io.KeyMap[ImGuiKey_Backspace] = kKeyBackspace;
  io.KeyMap[ImGuiKey_Space] = kKeySpace;
  io.KeyMap[ImGuiKey_Enter] = kKeyEnter;
  io.KeyMap[ImGuiKey_Escape] = kKeyEscape;
  io.KeyMap[ImGuiKey_A] = 'A';
  io.KeyMap[ImGuiKey_C] = 'C';
  io.KeyMap[ImGuiKey_V] = 'V';
  io.KeyMap[ImGuiKey_X] = 'X';
  io.KeyMap[ImGuiKey_Y] = 'Y';
  io.KeyMap[ImGuiKey_Z] = 'Z';
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (options_.load_fonts && tb::Exists(font)) io.Fonts->AddFontFromFileTTF(font, 16.0f);
  ApplyStyle();
  ImGui_ImplOpenGL3_Init("#version 330 core");
  renderer_ = std::make_unique<Renderer>();
  std::string warning;
  settings_ = LoadGuiSettings(options_.config_dir, &warning);
  if (!warning.empty()) post(Message::kWarning, warning);
  settings_unreadable_ = !warning.empty();
  show_side_panel_ = settings_.side_panel;
  show_status_bar_ = settings_.status_bar;
  std::snprintf(output_dir_buf_, sizeof output_dir_buf_, "%s", outputDir().c_str());
  std::snprintf(screenshot_path_buf_, sizeof screenshot_path_buf_, "%s", outputPath("teachbench_screenshot.png").c_str());
  if (!options_.scene_path.empty()) openScene(options_.scene_path);
  if (select_tab_.empty() && !settings_.tab.empty()) select_tab_ = settings_.tab;
}

Workbench::~Workbench() {
  closing_ = true;
  for (RunningJob& j : jobs_) j.job->cancel();
  finishJobs(false, true);
  saveSettings();
  ImGui::SetCurrentContext(static_cast<ImGuiContext*>(imgui_));
  renderer_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(static_cast<ImGuiContext*>(imgui_));
}

void Workbench::post(Message::Level level, const std::string& text) {
  messages_.push_back({level, text, wall_time_});
  while (messages_.size() > 200) messages_.pop_front();
  if (level == Message::kError) {
    show_error_popup_ = true;
    error_popup_text_ = text;
  }
}

bool Workbench::openScene(const std::string& path) {
  try {
    std::string resolved = ResolveScenePath(path);
    auto sim = std::make_unique<Simulation>(LoadScene(resolved));
    // jobs stepping the old simulation end (and apply what they did) before it goes
    for (RunningJob& j : jobs_)
      if (j.uses_simulation) j.job->cancel();
    finishJobs(true, true);
    sim_ = std::move(sim);
    const SceneDesc& d = sim_->scene().desc();
    camera_.set(d.camera);
    render_settings_.light_direction = d.light_direction;
    render_settings_.ground_grid = d.ground;
    dragging_link_ = false;
    for (auto& cb : scene_callbacks_) cb();
    // the scene's workflow tab comes to the front
    if (!d.workflow.type.empty())
      for (const auto& p : panels_)
        if (d.workflow.type == p->workflow()) select_tab_ = p->title();
    selected_pick_ = hovered_pick_ = -1;
    buildDrawList();
    pushRecent(fs::weakly_canonical(resolved).string());
    post(Message::kInfo, "opened scene '" + d.name + "' (" + resolved + ")");
    return true;
  } catch (const UserError& e) {
    post(Message::kError, e.what());
    return false;
  }
}

void Workbench::saveScreenshot(const std::string& path) { pending_screenshot_ = path; }

std::string Workbench::outputDir() const {
  return settings_.output_dir.empty() ? DefaultOutputDir() : settings_.output_dir;
}

std::string Workbench::outputPath(const std::string& name) const { return (fs::path(outputDir()) / name).string(); }

void Workbench::setOutputDir(const std::string& dir) {
  settings_.output_dir = dir.empty() ? "" : fs::absolute(dir).lexically_normal().string();
  std::snprintf(output_dir_buf_, sizeof output_dir_buf_, "%s", outputDir().c_str());
  saveSettings();
  post(Message::kInfo, "the panels' default outputs go to " + outputDir());
}

std::string Workbench::setting(const std::string& key, const std::string& fallback) const {
  const auto it = settings_.panels.find(key);
  return it == settings_.panels.end() ? fallback : it->second;
}

void Workbench::setSetting(const std::string& key, const std::string& value) {
  if (setting(key, "\x01") == value) return;
  settings_.panels[key] = value;
  saveSettings();
}

void Workbench::saveSettings() {
  settings_.side_panel = show_side_panel_;
  settings_.status_bar = show_status_bar_;
  settings_.window_width = window_w_;
  settings_.window_height = window_h_;
  if (!selected_tab_.empty()) settings_.tab = selected_tab_;
  settings_.hidden_tabs.clear();
  for (const auto& p : panels_)
    if (!p->visible) settings_.hidden_tabs.push_back(p->title());
  try {
    if (settings_unreadable_) {
      // the file we could not read is kept beside, never overwritten (a newer teachbench's, say)
      std::error_code ec;
      const std::string path = GuiSettingsPath(options_.config_dir);
      fs::rename(path, path + ".unreadable", ec);
      settings_unreadable_ = false;
      if (!ec) post(Message::kWarning, "kept the unreadable settings file as " + path + ".unreadable");
    }
    SaveGuiSettings(options_.config_dir, settings_);
  } catch (const std::exception& e) {
    messages_.push_back({Message::kWarning, std::string("cannot save the GUI settings: ") + e.what(), wall_time_});
  }
}

void Workbench::reportInternalError(const std::string& where, const std::string& what) {
  post(Message::kError, "internal error in " + where + ": " + what +
                            " (a bug; the scene and any teaching session are kept; please report it)");
}

void Workbench::runGuarded(const char* what, const std::function<void()>& work) {
  try {
    work();
  } catch (const UserError& e) {
    post(Message::kError, e.what());
  } catch (const std::exception& e) {
    reportInternalError(what, e.what());
  } catch (...) {
    reportInternalError(what, "an unknown exception");
  }
}

namespace {

// What a panel's draw() may leave open when it throws, measured before it runs.
struct ImGuiDepths {
  ImGuiWindow* window;
  int tree, ids, colours, styles, fonts, groups, tab_bars, disabled, widths, wraps;
  static ImGuiDepths Now() {
    ImGuiContext& g = *ImGui::GetCurrentContext();
    ImGuiWindow* w = g.CurrentWindow;
    return {w, w->DC.TreeDepth, w->IDStack.Size, g.ColorStack.Size, g.StyleVarStack.Size, g.FontStack.Size,
            g.GroupStack.Size, g.CurrentTabBarStack.Size, g.DisabledStackSize, w->DC.ItemWidthStack.Size,
            w->DC.TextWrapPosStack.Size};
  }
};

// Closes, in the current window, what was opened since `d` (tables, tab bars,
// trees, IDs, groups, widths, wraps); with `whole`, everything the window
// opened (a child window the panel began).
void CloseWithinWindow(const ImGuiDepths& d, bool whole) {
  ImGuiContext& g = *ImGui::GetCurrentContext();
  ImGuiWindow* w = g.CurrentWindow;
  while (g.CurrentTable && (g.CurrentTable->OuterWindow == w || g.CurrentTable->InnerWindow == w)) ImGui::EndTable();
  if (!whole)
    while (g.CurrentTabBarStack.Size > d.tab_bars) ImGui::EndTabBar();
  while (w->DC.TreeDepth > (whole ? 0 : d.tree)) ImGui::TreePop();
  while (g.GroupStack.Size > d.groups && g.GroupStack.back().WindowID == w->ID) ImGui::EndGroup();
  while (w->IDStack.Size > (whole ? 1 : d.ids)) ImGui::PopID();
  while (w->DC.ItemWidthStack.Size > (whole ? 0 : d.widths)) ImGui::PopItemWidth();
  while (w->DC.TextWrapPosStack.Size > (whole ? 0 : d.wraps)) ImGui::PopTextWrapPos();
}

}  // namespace

// A panel's drawing that throws leaves ImGui's stacks half open: the windows,
// tables, trees, IDs and styles it began inside its tab are closed again (as
// far as they go back to the tab), the error is shown once (not every frame),
// and the tab goes on being drawn.
void Workbench::drawGuarded(const char* title, const std::function<void()>& body) {
  const ImGuiDepths before = ImGuiDepths::Now();
  std::string what;
  try {
    body();
    return;
  } catch (const UserError& e) {
    what = e.what();
  } catch (const std::exception& e) {
    what = std::string("internal error in the ") + title + " tab: " + e.what() +
           " (a bug; the scene and any teaching session are kept; please report it)";
  } catch (...) {
    what = std::string("internal error in the ") + title + " tab: an unknown exception";
  }
  ImGuiContext& g = *ImGui::GetCurrentContext();
  while (g.CurrentWindow != before.window) {
    CloseWithinWindow(before, true);
    const ImGuiWindowFlags f = g.CurrentWindow->Flags;
    if (f & ImGuiWindowFlags_ChildWindow) ImGui::EndChild();
    else if (f & ImGuiWindowFlags_Popup) ImGui::EndPopup();
    else ImGui::End();
  }
  CloseWithinWindow(before, false);
  while (g.DisabledStackSize > before.disabled) ImGui::EndDisabled();
  while (g.ColorStack.Size > before.colours) ImGui::PopStyleColor();
  while (g.StyleVarStack.Size > before.styles) ImGui::PopStyleVar();
  while (g.FontStack.Size > before.fonts) ImGui::PopFont();
  if (what != last_draw_error_) post(Message::kError, what);
  last_draw_error_ = what;
}

Panel* Workbench::panel(const std::string& title) const {
  for (const auto& p : panels_)
    if (title == p->title()) return p.get();
  return nullptr;
}

void Workbench::addPanel(std::unique_ptr<Panel> panel) {
  for (const std::string& t : settings_.hidden_tabs)
    if (t == panel->title()) panel->visible = false;
  // a panel added after the scene opened may be its workflow's tab
  if (sim_ && !sim_->scene().desc().workflow.type.empty() && sim_->scene().desc().workflow.type == panel->workflow())
    select_tab_ = panel->title();
  panels_.push_back(std::move(panel));
}

Job& Workbench::startJob(const std::string& name, Job::Work work, std::function<void(Job&)> on_done,
                         bool uses_simulation) {
  RunningJob j;
  j.job = std::make_unique<Job>(name, std::move(work));
  j.on_done = std::move(on_done);
  j.uses_simulation = uses_simulation;
  jobs_.push_back(std::move(j));
  return *jobs_.back().job;
}

bool Workbench::simulationBusy() const {
  for (const RunningJob& j : jobs_)
    if (j.uses_simulation) return true;
  return false;
}

// Applies the results of finished jobs (all of them, or those stepping the
// simulation), waiting for them when `wait`. The frame's hold on the
// simulation is let go while waiting, so the work can finish its last slice.
void Workbench::finishJobs(bool simulation_only, bool wait) {
  for (size_t i = 0; i < jobs_.size();) {
    RunningJob& j = jobs_[i];
    if ((simulation_only && !j.uses_simulation) || (!wait && !j.job->done())) {
      ++i;
      continue;
    }
    if (!j.job->done()) {
      if (frame_lock_ && frame_lock_->owns_lock()) {
        frame_lock_->unlock();
        j.job->wait();
        frame_lock_->lock();
      } else {
        j.job->wait();
      }
    }
    j.job->wait();
    RunningJob done = std::move(j);
    jobs_.erase(jobs_.begin() + long(i));
    if (!done.job->error().empty()) post(Message::kError, done.job->name() + ": " + done.job->error());
    if (done.on_done) runGuarded(done.job->name().c_str(), [&] { done.on_done(*done.job); });
  }
}

void Workbench::waitForJobs() {
  while (!jobs_.empty()) finishJobs(false, true);  // an on_done may start another job
}

void Workbench::cameraPreset(const std::string& name) {
  CameraDesc d = camera_.desc();
  if (name == "front") { d.yaw_deg = 0; d.pitch_deg = 10; }
  else if (name == "side") { d.yaw_deg = 90; d.pitch_deg = 10; }
  else if (name == "top") { d.yaw_deg = 0; d.pitch_deg = 89; }
  else if (name == "iso") { d.yaw_deg = 45; d.pitch_deg = 30; }
  camera_.set(d);
  if (name == "frame" || name == "top" || name == "iso" || name == "front" || name == "side") {
    if (sim_) {
      Eigen::Vector3d c;
      double r;
      sim_->scene().bounds(draw_list_, &c, &r);
      if (name == "frame") camera_.frame(c, r);
      else camera_.frame(c, r * 0.8);
    }
  }
}

void Workbench::viewRect(double* x, double* y, double* w, double* h) const {
  double menu = ImGui::GetFrameHeight();
  *x = 0;
  *y = menu;
  *w = window_w_ - (show_side_panel_ ? kSidePanelWidth : 0);
  *h = window_h_ - menu - (show_status_bar_ ? StatusBarHeight() : 0);
}

void Workbench::feedImGui(const InputFrame& in) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(in.window_width), float(in.window_height));
  if (in.window_width > 0)
    io.DisplayFramebufferScale = ImVec2(float(in.framebuffer_width) / in.window_width,
                                        float(in.framebuffer_height) / in.window_height);
  io.DeltaTime = float(std::max(1e-4, in.dt));
  io.MousePos = in.mouse_x < 0 ? ImVec2(-FLT_MAX, -FLT_MAX) : ImVec2(float(in.mouse_x), float(in.mouse_y));
  for (int i = 0; i < 3; ++i) io.MouseDown[i] = in.mouse_down[i];
  io.MouseWheel = float(in.wheel);
  for (int k = 0; k < kKeyCount && k < int(IM_ARRAYSIZE(io.KeysDown)); ++k) io.KeysDown[k] = in.keys_down[k];
  io.KeyCtrl = in.ctrl;
  io.KeyShift = in.shift;
  io.KeyAlt = in.alt;
  for (unsigned c : in.chars) io.AddInputCharacter(c);
}

bool Workbench::frame(const InputFrame& in) {
  ImGui::SetCurrentContext(static_cast<ImGuiContext*>(imgui_));
  wall_time_ += in.dt;
  window_w_ = in.window_width;
  window_h_ = in.window_height;
  fb_w_ = in.framebuffer_width;
  fb_h_ = in.framebuffer_height;
  if (in.close_requested) quit_ = true;
  finishJobs(false, false);  // results of jobs that ended since the last frame
  // panels read the simulation while they draw; jobs stepping it wait meanwhile
  std::unique_lock<std::mutex> lock(sim_mutex_);
  frame_lock_ = &lock;
  feedImGui(in);
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  open_menu_.clear();
  // a press while a menu or popup was open closes it: it is not a click on the view
  if (in.mouse_down[0] && !prev_down_[0]) press_closed_popup_ = popup_was_open_;
  else if (!in.mouse_down[0]) press_closed_popup_ = false;
  overlay_.clear();  // panels refill it while they draw

  drawMenuBar();
  if (show_side_panel_) drawSidePanel();
  if (show_status_bar_) drawStatusBar();
  drawOpenDialog();
  drawErrorPopup();
  handleViewInput(in);

  // sync point: apply what the panels asked for
  auto commands = std::move(commands_);
  commands_.clear();
  for (auto& c : commands) runGuarded("a queued command", c);
  if (sim_ && !simulationBusy()) {
    bool was_diverged = sim_->world().diverged();
    sim_->advance(in.dt);
    if (!was_diverged && sim_->world().diverged()) post(Message::kError, sim_->statusMessage());
  }

  buildDrawList();
  popup_was_open_ = ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  ImGui::Render();
  frame_lock_ = nullptr;
  lock.unlock();  // the GPU work below reads only the draw list and the (immutable) meshes

  // 3D view, then the UI on top
  double vx, vy, vw, vh;
  viewRect(&vx, &vy, &vw, &vh);
  double sx = in.window_width > 0 ? double(fb_w_) / in.window_width : 1.0;
  double sy = in.window_height > 0 ? double(fb_h_) / in.window_height : 1.0;
  glViewport(0, 0, fb_w_, fb_h_);
  glClearColor(0.08f, 0.09f, 0.10f, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (sim_) {
    Eigen::Vector3d c;
    double r;
    sim_->scene().bounds(draw_list_, &c, &r);
    render_settings_.scene_center = c;
    render_settings_.scene_radius = r;
    int px = int(vx * sx), pw = int(vw * sx), ph = int(vh * sy);
    int py = fb_h_ - int((vy + vh) * sy);  // GL origin is bottom-left
    renderer_->render(draw_list_, sim_->scene().meshes(), camera_, render_settings_, px, py, pw, ph);
  }
  glViewport(0, 0, fb_w_, fb_h_);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  if (!pending_screenshot_.empty()) {
    std::string path = pending_screenshot_;
    pending_screenshot_.clear();
    Image img;
    img.width = fb_w_;
    img.height = fb_h_;
    img.rgba = ReadFramebuffer(0, 0, fb_w_, fb_h_);
    try {
      WritePng(path, img);
      post(Message::kInfo, "screenshot saved to " + path);
    } catch (const UserError& e) {
      post(Message::kError, e.what());
    }
  }
  for (int i = 0; i < 3; ++i) prev_down_[i] = in.mouse_down[i];
  return !quit_;
}

void Workbench::buildDrawList() {
  draw_list_.clear();
  if (!sim_) return;
  sim_->appendDrawList(draw_list_, show_contacts_);
  draw_list_.items.insert(draw_list_.items.end(), overlay_.items.begin(), overlay_.items.end());
  draw_list_.lines.insert(draw_list_.lines.end(), overlay_.lines.begin(), overlay_.lines.end());
  draw_list_.overlay_lines.insert(draw_list_.overlay_lines.end(), overlay_.overlay_lines.begin(),
                                  overlay_.overlay_lines.end());
  for (DrawItem& it : draw_list_.items)
    it.highlight = it.pick_id >= 0 && (it.pick_id == hovered_pick_ || it.pick_id == selected_pick_);
}

void Workbench::handleViewInput(const InputFrame& in) {
  ImGuiIO& io = ImGui::GetIO();
  double vx, vy, vw, vh;
  viewRect(&vx, &vy, &vw, &vh);
  bool inside = in.mouse_x >= vx && in.mouse_x < vx + vw && in.mouse_y >= vy && in.mouse_y < vy + vh;
  bool ui_wants = io.WantCaptureMouse && !dragging_view_;
  bool pressed[3], released[3];
  for (int i = 0; i < 3; ++i) {
    pressed[i] = in.mouse_down[i] && !prev_down_[i];
    released[i] = !in.mouse_down[i] && prev_down_[i];
  }
  if (press_closed_popup_) pressed[0] = false;  // that press closed a menu or dialog
  if (inside && !ui_wants && sim_) {
    Ray ray = camera_.rayThroughPixel(in.mouse_x - vx, in.mouse_y - vy, vw, vh);
    hovered_pick_ = PickRay(draw_list_, sim_->scene().meshes(), ray.origin, ray.direction).pick_id;
  } else if (!dragging_view_) {
    hovered_pick_ = -1;
  }
  if (pressed[0] && !in.shift && inside && !ui_wants && sim_ && hovered_pick_ >= 0 &&
      sim_->pickTarget(hovered_pick_).robot >= 0) {
    // grab a robot link: a spring (running) or IK (paused) pulls it to the cursor
    Ray ray = camera_.rayThroughPixel(in.mouse_x - vx, in.mouse_y - vy, vw, vh);
    PickHit hit = PickRay(draw_list_, sim_->scene().meshes(), ray.origin, ray.direction);
    if (sim_->beginDrag(hit.pick_id, hit.point)) {
      dragging_link_ = true;
      last_x_ = in.mouse_x;
      last_y_ = in.mouse_y;
      drag_plane_point_ = hit.point;
      selected_pick_ = hit.pick_id;
    }
  }
  bool on_link = pressed[0] && !in.shift && inside && !ui_wants && sim_ && hovered_pick_ >= 0 &&
                 sim_->pickTarget(hovered_pick_).robot >= 0;
  if (dragging_link_) {
    Eigen::Vector3d target;
    if (in.mouse_down[0]) {
      // the twist gesture: Alt + drag sideways, or the wheel, turns the joint
      // along the grabbed link (wrist yaw for a forearm or hand)
      const double twist = (in.alt ? (in.mouse_x - last_x_) * 0.01 : 0.0) + in.wheel * 0.1;  // rad
      if (twist != 0.0) commands_.push_back([this, twist] { if (sim_) sim_->twistDrag(twist); });
      else if (!in.alt && dragPlaneHit(in, &target)) commands_.push_back([this, target] { if (sim_) sim_->dragTo(target); });
      last_x_ = in.mouse_x;
      last_y_ = in.mouse_y;
    } else {
      dragging_link_ = false;
      commands_.push_back([this] { if (sim_) sim_->endDrag(); });
    }
  } else if ((pressed[0] || pressed[1] || pressed[2]) && inside && !ui_wants && !on_link) {
    // a press on a robot link never orbits, even when the grab failed
    dragging_view_ = true;
    press_x_ = last_x_ = in.mouse_x;
    press_y_ = last_y_ = in.mouse_y;
  }
  if (dragging_view_) {
    double dx = in.mouse_x - last_x_, dy = in.mouse_y - last_y_;
    if (in.mouse_down[0] && !in.shift) camera_.rotate(dx, dy);
    else if (in.mouse_down[1] || in.mouse_down[2] || (in.mouse_down[0] && in.shift)) camera_.pan(dx, dy, vh);
    last_x_ = in.mouse_x;
    last_y_ = in.mouse_y;
    if (released[0] && std::hypot(in.mouse_x - press_x_, in.mouse_y - press_y_) < 4.0) {
      selected_pick_ = hovered_pick_;  // a click, not a drag: select what is under the cursor
      if (sim_ && selected_pick_ >= 0)
        post(Message::kInfo, "selected " + sim_->scene().pickable(selected_pick_)->name);
    }
    if (!in.mouse_down[0] && !in.mouse_down[1] && !in.mouse_down[2]) dragging_view_ = false;
  }
  if (inside && !io.WantCaptureMouse && in.wheel != 0 && !dragging_link_) camera_.zoom(in.wheel);
  if (!io.WantCaptureKeyboard) {
    if (ImGui::IsKeyPressed(kKeyF1 + 0, false)) show_about_ = true;
    if (ImGui::IsKeyPressed('F', false)) cameraPreset("frame");
    if (in.ctrl && ImGui::IsKeyPressed('O', false)) show_open_dialog_ = true;
    if (in.ctrl && ImGui::IsKeyPressed('Q', false)) quit_ = true;
  }
}

bool Workbench::dragPlaneHit(const InputFrame& in, Eigen::Vector3d* p) const {
  // the drag moves in the plane through the grabbed point facing the camera
  double vx, vy, vw, vh;
  viewRect(&vx, &vy, &vw, &vh);
  Ray ray = camera_.rayThroughPixel(in.mouse_x - vx, in.mouse_y - vy, vw, vh);
  Eigen::Vector3d n = (camera_.target() - camera_.eye()).normalized();
  double denom = ray.direction.dot(n);
  if (std::abs(denom) < 1e-9) return false;
  double t = (drag_plane_point_ - ray.origin).dot(n) / denom;
  if (t <= 0) return false;
  *p = ray.origin + t * ray.direction;
  return true;
}

void Workbench::drawMenuBar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    open_menu_ = "File";
    if (ImGui::MenuItem("Open scene...", "Ctrl+O")) show_open_dialog_ = true;
    if (ImGui::BeginMenu("Recent files", !settings_.recent_scenes.empty())) {
      for (const std::string& r : settings_.recent_scenes)
        if (ImGui::MenuItem(r.c_str())) commands_.push_back([this, r] { openScene(r); });
      ImGui::EndMenu();
    }
    ImGui::Separator();
    ImGui::InputText("##shot", screenshot_path_buf_, sizeof screenshot_path_buf_);
    if (ImGui::MenuItem("Save screenshot")) saveScreenshot(screenshot_path_buf_);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) quit_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    open_menu_ = "View";
    if (ImGui::MenuItem("Frame all", "F")) cameraPreset("frame");
    if (ImGui::MenuItem("Front")) cameraPreset("front");
    if (ImGui::MenuItem("Side")) cameraPreset("side");
    if (ImGui::MenuItem("Top")) cameraPreset("top");
    if (ImGui::MenuItem("Isometric")) cameraPreset("iso");
    if (ImGui::MenuItem("Reset to scene camera") && sim_) camera_.set(sim_->scene().desc().camera);
    ImGui::Separator();
    ImGui::MenuItem("Side panel", nullptr, &show_side_panel_);
    ImGui::MenuItem("Status bar", nullptr, &show_status_bar_);
    for (auto& p : panels_) ImGui::MenuItem(p->title(), nullptr, &p->visible);
    ImGui::Separator();
    ImGui::MenuItem("Shadows", nullptr, &render_settings_.shadows);
    ImGui::MenuItem("Ground grid", nullptr, &render_settings_.ground_grid);
    ImGui::MenuItem("Contacts and forces", nullptr, &show_contacts_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    open_menu_ = "Help";
    if (ImGui::MenuItem("Controls and about", "F1")) show_about_ = true;
    ImGui::EndMenu();
  }
  if (sim_) {
    ImGui::SameLine(ImGui::GetWindowWidth() - 260);
    ImGui::TextDisabled("scene: %s", sim_->scene().desc().name.c_str());
  }
  ImGui::EndMainMenuBar();
  if (show_about_) {
    ImGui::OpenPopup("About teachbench");
    show_about_ = false;
  }
  if (ImGui::BeginPopupModal("About teachbench", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("teachbench: teach, edit and replay robot motions in ODE.");
    ImGui::Separator();
    ImGui::BulletText("Left drag: orbit   Right/middle drag or Shift+left: pan");
    ImGui::BulletText("Wheel: zoom   F: frame all   Click: select");
    ImGui::BulletText("Ctrl+O: open scene   Ctrl+Q: quit");
    if (ImGui::Button("Close")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void Workbench::drawSidePanel() {
  double menu = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(float(window_w_) - kSidePanelWidth, float(menu)));
  ImGui::SetNextWindowSize(ImVec2(kSidePanelWidth, float(window_h_ - menu - (show_status_bar_ ? StatusBarHeight() : 0))));
  ImGui::Begin("##side", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (ImGui::BeginTabBar("##tabs", ImGuiTabBarFlags_FittingPolicyResizeDown)) {
    // one tab per panel: the shell's, then the workflows'; the scene's
    // workflow tab is brought to the front when the scene opens
    auto tab = [&](const char* title, const std::function<void()>& body) {
      const bool select = select_tab_ == title;
      if (ImGui::BeginTabItem(title, nullptr, select ? ImGuiTabItemFlags_SetSelected : 0)) {
        selected_tab_ = title;
        ImGui::BeginChild("##tab_body");
        drawGuarded(title, body);
        ImGui::EndChild();
        ImGui::EndTabItem();
      }
      if (select) select_tab_.clear();
    };
    tab("Scene", [this] { drawScenePanel(); });
    for (auto& p : panels_) {
      if (!p->visible) continue;
      ImGui::PushID(p.get());
      tab(p->title(), [&p] { p->draw(); });
      ImGui::PopID();
    }
    ImGui::EndTabBar();
  }
  ImGui::End();
}

// Running jobs in the status bar's right part, `width` px wide: the newest
// with its progress and a Cancel button (the layout of the panels does not
// move); the label is shortened to fit the bar.
void Workbench::drawJobs(float x, float width) {
  if (jobs_.empty()) return;
  RunningJob& j = jobs_.back();
  ImGui::SameLine(x);
  ImGui::PushID(j.job.get());
  const std::string status = j.job->status();
  char overlay[256];
  std::snprintf(overlay, sizeof overlay, "%s%s %.0f %%%s%s", j.job->name().c_str(),
                jobs_.size() > 1 ? (" (+" + std::to_string(jobs_.size() - 1) + ")").c_str() : "",
                100 * j.job->progress(), status.empty() ? "" : ": ", status.c_str());
  const ImGuiStyle& st = ImGui::GetStyle();
  const float cancel_w = std::max(ImGui::CalcTextSize("Cancel").x, ImGui::CalcTextSize("stopping").x) + 2 * st.FramePadding.x;
  const float bar_w = std::max(40.0f, width - cancel_w - st.ItemSpacing.x);
  const std::string label = FitText(overlay, bar_w - 2 * st.FramePadding.x);
  ImGui::ProgressBar(float(j.job->progress()), ImVec2(bar_w, ImGui::GetFrameHeight()), label.c_str());
  shell_rects_.rememberLastItem("job_label");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", overlay);
  ImGui::SameLine();
  if (j.job->cancelRequested()) {
    ImGui::TextDisabled("stopping");
  } else if (ImGui::Button("Cancel", ImVec2(cancel_w, 0))) {
    j.job->cancel();
  }
  shell_rects_.rememberLastItem("job_cancel");
  ImGui::PopID();
}

void Workbench::drawScenePanel() {
  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!sim_) {
      ImGui::TextWrapped("No scene loaded. File > Open scene...");
    } else {
      const SceneDesc& d = sim_->scene().desc();
      ImGui::Text("%s", d.name.c_str());
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextDisabled("%s", d.source_path.c_str());
      ImGui::PopTextWrapPos();
      ImGui::Text("%zu objects, %zu robots%s", d.objects.size(), d.robots.size(),
                  d.person.present ? ", 1 person" : "");
      if (!d.workflow.type.empty()) ImGui::Text("workflow: %s", d.workflow.type.c_str());
      if (ImGui::BeginListBox("##objects", ImVec2(-1, 120))) {
        for (int id = 0; const Pickable* p = sim_->scene().pickable(id); ++id) {
          if (ImGui::Selectable(p->name.c_str(), selected_pick_ == id)) selected_pick_ = id;
        }
        ImGui::EndListBox();
      }
    }
  }
  if (ImGui::CollapsingHeader("Camera")) {
    CameraDesc c = camera_.desc();
    bool changed = false;
    float yaw = float(c.yaw_deg), pitch = float(c.pitch_deg), dist = float(c.distance);
    changed |= ImGui::SliderFloat("yaw (deg)", &yaw, -180, 180);
    changed |= ImGui::SliderFloat("pitch (deg)", &pitch, -89, 89);
    changed |= ImGui::SliderFloat("distance (m)", &dist, 0.1f, 20.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    if (changed) {
      c.yaw_deg = yaw;
      c.pitch_deg = pitch;
      c.distance = dist;
      commands_.push_back([this, c] { camera_.set(c); });
    }
    ImGui::Text("target %.2f %.2f %.2f", c.target.x(), c.target.y(), c.target.z());
  }
  if (sim_ && ImGui::CollapsingHeader("Simulation", ImGuiTreeNodeFlags_DefaultOpen)) drawSimulationPanel();
  if (ImGui::CollapsingHeader("Output folder")) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("where the tabs' default files go (models, teaching sessions, recordings, exports); "
                        "remembered");
    ImGui::PopTextWrapPos();
    ImGui::SetNextItemWidth(-1);
    ImGui::InputText("##output_dir", output_dir_buf_, sizeof output_dir_buf_);
    shell_rects_.rememberLastItem("output_dir");
    if (ImGui::Button("Use this folder")) commands_.push_back([this, d = std::string(output_dir_buf_)] { setOutputDir(d); });
    shell_rects_.rememberLastItem("set_output_dir");
    ImGui::SameLine();
    if (ImGui::Button("Default")) commands_.push_back([this] { setOutputDir(""); });
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", DefaultOutputDir().c_str());
  }
  if (ImGui::CollapsingHeader("Messages")) {
    for (auto it = messages_.rbegin(); it != messages_.rend() && it - messages_.rbegin() < 30; ++it) {
      ImVec4 col = it->level == Message::kError ? ImVec4(1, 0.45f, 0.4f, 1)
                   : it->level == Message::kWarning ? ImVec4(1, 0.8f, 0.3f, 1) : ImVec4(0.8f, 0.8f, 0.8f, 1);
      ImGui::PushStyleColor(ImGuiCol_Text, col);
      ImGui::TextWrapped("%s", it->text.c_str());
      ImGui::PopStyleColor();
    }
  }
}

void Workbench::drawSimulationPanel() {
  StepControl& c = sim_->control();
  if (ImGui::Button(c.paused() ? "Run" : "Pause")) commands_.push_back([this] { sim_->control().togglePause(); });
  shell_rects_.rememberLastItem("pause");
  ImGui::SameLine();
  if (ImGui::Button("Step")) commands_.push_back([this] { sim_->control().requestSingleStep(); });
  shell_rects_.rememberLastItem("step");
  ImGui::SameLine();
  if (ImGui::Button("Reset")) commands_.push_back([this] { sim_->reset(); });
  shell_rects_.rememberLastItem("reset");
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s", sim_->statusMessage().c_str());
  ImGui::PopTextWrapPos();
  // who steps the robots: the scene's rule, or the user's choice (rebuilds the world as Reset does)
  {
    const char* names[] = {"auto (the scene's rule)", "joint space", "ODE"};
    const Stepper choices[] = {Stepper::kAuto, Stepper::kJointSpace, Stepper::kOde};
    int current = 0;
    for (int i = 0; i < 3; ++i)
      if (sim_->stepperChoice() == choices[i]) current = i;
    ImGui::SetNextItemWidth(std::floor(ImGui::GetContentRegionAvail().x * 0.55f));
    ImGui::BeginDisabled(simulationBusy());
    if (ImGui::BeginCombo("stepper", names[current])) {
      const char* ids[] = {"stepper_auto", "stepper_joint_space", "stepper_ode"};
      for (int i = 0; i < 3; ++i) {
        if (ImGui::Selectable(names[i], i == current) && i != current)
          commands_.push_back([this, s = choices[i]] { sim_->setStepper(s); });  // a refusal is a UserError message
        shell_rects_.rememberLastItem(ids[i]);
      }
      ImGui::EndCombo();
    }
    ImGui::EndDisabled();
    shell_rects_.rememberLastItem("stepper_choice");
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("now: %s%s%s\nChanging it restarts the simulation from the scene's initial state.",
                        sim_->world().jointSpaceActive() ? "joint space" : "ODE",
                        sim_->world().stepperReason().empty() ? "" : " - ", sim_->world().stepperReason().c_str());
  }
  float speed = float(c.speedFactor());
  if (ImGui::SliderFloat("speed", &speed, 0.1f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic))
    commands_.push_back([this, speed] { sim_->control().setSpeedFactor(speed); });
  ImGui::Text("t = %.3f s   steps %llu   dt %.1f ms", sim_->world().time(),
              static_cast<unsigned long long>(sim_->world().stepCount()), sim_->world().options().timestep * 1e3);
  ImGui::Checkbox("draw contacts and force arrows", &show_contacts_);
  ImGui::PushTextWrapPos(0.0f);
  for (const GroupPairStats& g : sim_->contactStats()) {
    ImGui::Bullet();
    ImGui::TextWrapped("%s-%s: max %.1f N, %d steps", g.group_a.c_str(), g.group_b.c_str(), g.max_force,
                       g.steps_in_contact);
  }
  ImGui::PopTextWrapPos();
  if (simulationBusy()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "a background job is stepping the simulation");
}

const Message* Workbench::statusMessage() const {
  if (messages_.empty()) return nullptr;
  const Message& m = messages_.back();
  return wall_time_ - m.time < StatusSeconds(m.level) ? &m : nullptr;
}

void Workbench::drawStatusBar() {
  const float height = StatusBarHeight();
  ImGui::SetNextWindowPos(ImVec2(0, float(window_h_) - height));
  ImGui::SetNextWindowSize(ImVec2(float(window_w_), height));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoSavedSettings);
  ImGui::AlignTextToFramePadding();
  ImGui::Text("%.0f FPS", ImGui::GetIO().Framerate);
  ImGui::SameLine(90);
  ImGui::Text("sim %.3f s", sim_ ? sim_->world().time() : 0.0);
  ImGui::SameLine(200);
  ImGui::Text("RTF %.2f", sim_ ? sim_->control().realTimeFactor() : 0.0);
  // the jobs take the right part (at most 380 px, 40 % of a narrow window)
  const float right = ImGui::GetWindowContentRegionMax().x;
  const float jobs_w = jobs_.empty() ? 0.0f : std::min(380.0f, 0.4f * float(window_w_));
  const float jobs_x = right - jobs_w;
  ImGui::SameLine(290);
  // who steps the world and unconverged contact solves (issue 24); why ODE
  // steps it is said once as a message when the scene's auto rule hands it over
  if (sim_) {
    const SolverStats& st = sim_->world().solverStats();
    ImGui::Text("%s", sim_->world().jointSpaceActive() ? "joint space" : "ODE");
    shell_rects_.rememberLastItem("stepper");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", sim_->world().stepperReason().c_str());
    if (st.unconverged > 0) {
      ImGui::SameLine();
      ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%llu unconverged", (unsigned long long)st.unconverged);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%llu of %llu contact solves ended above the tolerance (worst residual %.3g)",
                          (unsigned long long)st.unconverged, (unsigned long long)st.solves, st.worst_residual);
    }
    const std::string note = sim_->stepperNote();
    if (note != said_stepper_note_) {
      said_stepper_note_ = note;
      if (!note.empty()) post(Message::kWarning, note);
    }
    ImGui::SameLine(0, 16);
  }
  const float msg_x = ImGui::GetCursorPosX();
  if (const Message* m = statusMessage()) {
    const ImVec4 col = m->level == Message::kError ? ImVec4(1, 0.45f, 0.4f, 1)
                       : m->level == Message::kWarning ? ImVec4(1, 0.8f, 0.3f, 1) : ImVec4(0.75f, 0.78f, 0.8f, 1);
    const float avail = (jobs_.empty() ? right : jobs_x - ImGui::GetStyle().ItemSpacing.x) - msg_x;
    const std::string shown = FitText(m->text, avail);
    ImGui::TextColored(col, "%s", shown.c_str());
    shell_rects_.rememberLastItem("status_message");
    if (shown != m->text && ImGui::IsItemHovered()) {
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 40);
      ImGui::TextUnformatted(m->text.c_str());
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
  }
  drawJobs(jobs_x, jobs_w);
  ImGui::End();
  ImGui::PopStyleVar();
}

// The open dialog: the name field has the keyboard and starts empty; a click
// on a bundled scene opens it (the dialog closes), as Enter or Open does for
// the typed name or path.
void Workbench::drawOpenDialog() {
  if (show_open_dialog_) {
    ImGui::OpenPopup("Open scene");
    show_open_dialog_ = false;
    open_path_buf_[0] = '\0';
  }
  ImGui::SetNextWindowSize(ImVec2(std::min(560.0f, float(window_w_) - 40), 0), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Open scene", nullptr)) return;
  ImGui::TextUnformatted("Scene file or bundled scene name:");
  ImGui::SetNextItemWidth(-1);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  bool enter = ImGui::InputText("##path", open_path_buf_, sizeof open_path_buf_, ImGuiInputTextFlags_EnterReturnsTrue);
  shell_rects_.rememberLastItem("open_path");
  ImGui::TextUnformatted("Bundled scenes (click to open):");
  std::error_code ec;
  fs::path dir = fs::path(AssetsDir()) / "scenes";
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string open;
  for (const std::string& n : names) {
    if (ImGui::Selectable(n.c_str())) open = n;
    shell_rects_.rememberLastItem("open_" + n);
  }
  if (ImGui::Button("Open") || enter) open = open_path_buf_;
  shell_rects_.rememberLastItem("open_button");
  if (!open.empty()) {
    commands_.push_back([this, open] { openScene(open); });
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

void Workbench::drawErrorPopup() {
  if (show_error_popup_) {
    ImGui::OpenPopup("Error");
    show_error_popup_ = false;
  }
  ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
  if (ImGui::BeginPopupModal("Error", nullptr)) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.55f, 0.5f, 1));
    ImGui::TextWrapped("%s", error_popup_text_.c_str());
    ImGui::PopStyleColor();
    if (ImGui::Button("OK")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void Workbench::pushRecent(const std::string& path) {
  std::vector<std::string>& recent = settings_.recent_scenes;
  recent.erase(std::remove(recent.begin(), recent.end(), path), recent.end());
  recent.insert(recent.begin(), path);
  if (recent.size() > kRecentMax) recent.resize(kRecentMax);
  saveSettings();
}

}  // namespace tb
