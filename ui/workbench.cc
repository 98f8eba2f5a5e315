#include "ui/workbench.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/scene/scene.h"
#include "ui/gl.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
constexpr float kSidePanelWidth = 400.0f;
constexpr float kStatusBarHeight = 26.0f;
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

std::string DefaultConfigDir() {
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x) return std::string(x) + "/teachbench";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.config/teachbench";
  return ".teachbench";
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
  loadRecent();
  if (!options_.scene_path.empty()) openScene(options_.scene_path);
}

Workbench::~Workbench() {
  for (RunningJob& j : jobs_) j.job->cancel();
  finishJobs(false, true);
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

void Workbench::addPanel(std::unique_ptr<Panel> panel) {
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
    if (done.on_done) done.on_done(*done.job);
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
  *h = window_h_ - menu - (show_status_bar_ ? kStatusBarHeight : 0);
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
  for (auto& c : commands) c();
  if (sim_ && !simulationBusy()) {
    bool was_diverged = sim_->world().diverged();
    sim_->advance(in.dt);
    if (!was_diverged && sim_->world().diverged()) post(Message::kError, sim_->statusMessage());
  }

  buildDrawList();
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
    if (ImGui::BeginMenu("Recent files", !recent_.empty())) {
      for (const std::string& r : recent_)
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
  ImGui::SetNextWindowSize(ImVec2(kSidePanelWidth, float(window_h_ - menu - (show_status_bar_ ? kStatusBarHeight : 0))));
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
        body();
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

// Running jobs in the status bar's right part: the newest with its progress
// and a cancel button (the layout of the panels does not move).
void Workbench::drawJobs() {
  if (jobs_.empty()) return;
  RunningJob& j = jobs_.back();
  const float width = 380;
  ImGui::SameLine(std::max(290.0f, float(window_w_) - width - 16));
  ImGui::PushID(j.job.get());
  const std::string status = j.job->status();
  char overlay[160];
  std::snprintf(overlay, sizeof overlay, "%s%s %.0f %%%s%s", j.job->name().c_str(),
                jobs_.size() > 1 ? (" (+" + std::to_string(jobs_.size() - 1) + ")").c_str() : "",
                100 * j.job->progress(), status.empty() ? "" : ": ", status.c_str());
  ImGui::ProgressBar(float(j.job->progress()), ImVec2(width - 70, kStatusBarHeight - 8), overlay);
  ImGui::SameLine();
  if (j.job->cancelRequested()) ImGui::TextDisabled("stopping");
  else if (ImGui::SmallButton("Cancel")) j.job->cancel();
  ImGui::PopID();
}

void Workbench::drawScenePanel() {
  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
    if (!sim_) {
      ImGui::TextWrapped("No scene loaded. File > Open scene...");
    } else {
      const SceneDesc& d = sim_->scene().desc();
      ImGui::Text("%s", d.name.c_str());
      ImGui::TextDisabled("%s", d.source_path.c_str());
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
  ImGui::SameLine();
  if (ImGui::Button("Step")) commands_.push_back([this] { sim_->control().requestSingleStep(); });
  ImGui::SameLine();
  if (ImGui::Button("Reset")) commands_.push_back([this] { sim_->reset(); });
  ImGui::SameLine();
  ImGui::TextDisabled("%s", sim_->statusMessage().c_str());
  float speed = float(c.speedFactor());
  if (ImGui::SliderFloat("speed", &speed, 0.1f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic))
    commands_.push_back([this, speed] { sim_->control().setSpeedFactor(speed); });
  ImGui::Text("t = %.3f s   steps %llu   dt %.1f ms", sim_->world().time(),
              static_cast<unsigned long long>(sim_->world().stepCount()), sim_->world().options().timestep * 1e3);
  ImGui::Checkbox("draw contacts and force arrows", &show_contacts_);
  for (const GroupPairStats& g : sim_->contactStats())
    ImGui::BulletText("%s-%s: max %.1f N, %d steps", g.group_a.c_str(), g.group_b.c_str(), g.max_force,
                      g.steps_in_contact);
  if (simulationBusy()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "a background job is stepping the simulation");
}

void Workbench::drawStatusBar() {
  ImGui::SetNextWindowPos(ImVec2(0, float(window_h_) - kStatusBarHeight));
  ImGui::SetNextWindowSize(ImVec2(float(window_w_), kStatusBarHeight));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove |
                   ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("%.0f FPS", ImGui::GetIO().Framerate);
  ImGui::SameLine(90);
  ImGui::Text("sim %.3f s", sim_ ? sim_->world().time() : 0.0);
  ImGui::SameLine(200);
  ImGui::Text("RTF %.2f", sim_ ? sim_->control().realTimeFactor() : 0.0);
  ImGui::SameLine(290);
  if (!messages_.empty()) {
    const Message& m = messages_.back();
    ImVec4 col = m.level == Message::kError ? ImVec4(1, 0.45f, 0.4f, 1)
                 : m.level == Message::kWarning ? ImVec4(1, 0.8f, 0.3f, 1) : ImVec4(0.75f, 0.78f, 0.8f, 1);
    ImGui::TextColored(col, "%s", m.text.c_str());
  }
  drawJobs();
  ImGui::End();
  ImGui::PopStyleVar();
}

void Workbench::drawOpenDialog() {
  if (show_open_dialog_) {
    ImGui::OpenPopup("Open scene");
    show_open_dialog_ = false;
  }
  ImGui::SetNextWindowSize(ImVec2(560, 0), ImGuiCond_Appearing);
  if (!ImGui::BeginPopupModal("Open scene", nullptr)) return;
  ImGui::Text("Scene file or bundled scene name:");
  ImGui::SetNextItemWidth(-1);
  bool enter = ImGui::InputText("##path", open_path_buf_, sizeof open_path_buf_, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::Text("Bundled scenes:");
  std::error_code ec;
  fs::path dir = fs::path(AssetsDir()) / "scenes";
  std::vector<std::string> names;
  for (auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  for (const std::string& n : names)
    if (ImGui::Selectable(n.c_str())) std::snprintf(open_path_buf_, sizeof open_path_buf_, "%s", n.c_str());
  if (ImGui::Button("Open") || enter) {
    std::string p = open_path_buf_;
    commands_.push_back([this, p] { openScene(p); });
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

void Workbench::loadRecent() {
  recent_.clear();
  std::string path = options_.config_dir + "/recent.json";
  if (!tb::Exists(path)) return;
  try {
    const JsonValue j = JsonDocument::Load(path).root();
    CheckFormatVersion(j, "teachbench-recent-files", 1, FormatKey::kOptional);
    std::vector<std::string> files = j.strings("files");
    j.finishAll();
    recent_ = std::move(files);
  } catch (const std::exception& e) {
    post(Message::kWarning, std::string("ignoring the unreadable recent-files list: ") + e.what());
  }
}

void Workbench::saveRecent() {
  try {
    fs::create_directories(options_.config_dir);
    nlohmann::json j = {{"version", 1}, {"files", recent_}};
    WriteFileAtomic(options_.config_dir + "/recent.json", j.dump(2));
  } catch (const std::exception& e) {
    post(Message::kWarning, std::string("cannot save recent files: ") + e.what());
  }
}

void Workbench::pushRecent(const std::string& path) {
  recent_.erase(std::remove(recent_.begin(), recent_.end(), path), recent_.end());
  recent_.insert(recent_.begin(), path);
  if (recent_.size() > kRecentMax) recent_.resize(kRecentMax);
  saveRecent();
}

}  // namespace tb
