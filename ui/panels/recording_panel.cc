#include "ui/panels/recording_panel.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>

#include <imgui.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/recording/recording_format.h"
#include "engine/scene/scene.h"
#include "ui/panels/panels.h"

namespace tb {

namespace fs = std::filesystem;

std::vector<RecordingEntry> ListRecordings(const std::string& root) {
  std::vector<RecordingEntry> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (!e.is_directory() || !tb::Exists(e.path() / "meta.json")) continue;
    RecordingEntry r;
    r.name = e.path().filename().string();
    r.path = e.path().string();
    try {
      RecordingMeta m = ParseMetaText(ReadFile((e.path() / "meta.json").string()), (e.path() / "meta.json").string());
      r.complete = m.complete;
      for (const StreamInfo& s : m.streams) {
        if (s.kind != StreamKind::kTime || s.rate_hz <= 0) continue;
        // rows from meta.json when complete, else from the file size (what was flushed)
        int64_t rows = s.rows;
        if (!m.complete) {
          auto size = fs::file_size(e.path() / s.file, ec);
          rows = ec ? 0 : int64_t((size > kStreamHeaderBytes ? size - kStreamHeaderBytes : 0) / (8 * s.columns.size()));
        }
        r.duration_s = double(rows) / s.rate_hz;
        break;
      }
    } catch (const std::exception&) {
      r.readable = false;
    }
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const RecordingEntry& a, const RecordingEntry& b) { return a.name < b.name; });
  return out;
}

namespace {

// "20240501-120000" (local time), made unique under root with "-2", "-3"...
std::string NewFolder(const std::string& root, const std::string& prefix) {
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  std::string base = (fs::path(root) / (prefix + stamp)).string();
  std::string dir = base;
  for (int i = 2; tb::Exists(dir); ++i) dir = base + "-" + std::to_string(i);
  return dir;
}

}  // namespace

RecordingPanel::RecordingPanel(Workbench& wb) : wb_(wb) {
  // recordings go into the output folder (the checkout's recordings/ by
  // default), the script field names a bundled script wherever the GUI runs
  root_ = wb_.outputDir();
  std::snprintf(script_buf_, sizeof script_buf_, "%s", (AssetsDir() + "/scripts/joint_replay.json").c_str());
  wb_.onSceneOpened([this] {
    // the old simulation is gone: close without touching it
    if (recorder_) {
      recorder_->orphan();
      recorder_.reset();
      if (video_) video_->close();
      video_.reset();
      wb_.post(Message::kInfo, "recording stopped (scene changed): " + last_dir_);
    }
    if (session_) {
      session_->orphan();
      session_.reset();
    }
    opened_.reset();
    robot_streams_.clear();
    playing_ = false;
    refresh();
  });
  refresh();
}

RecordingPanel::~RecordingPanel() {
  if (recorder_) recorder_->close();
  if (session_) session_->finish();
}

void RecordingPanel::setRecordingsRoot(const std::string& root) {
  root_ = root;
  refresh();
}

void RecordingPanel::remember(const std::string& label) {
  ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rects_[label] = {a.x, a.y, b.x, b.y};
}

bool RecordingPanel::widgetRect(const std::string& label, float* x0, float* y0, float* x1, float* y1) const {
  auto it = rects_.find(label);
  if (it == rects_.end()) return false;
  *x0 = it->second[0];
  *y0 = it->second[1];
  *x1 = it->second[2];
  *y1 = it->second[3];
  return true;
}

void RecordingPanel::refresh() {
  std::string keep = selected_ >= 0 && selected_ < int(entries_.size()) ? entries_[size_t(selected_)].name : "";
  entries_ = ListRecordings(root_);
  selected_ = -1;
  for (size_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].name == keep) selected_ = int(i);
}

void RecordingPanel::startRecording() {
  Simulation* sim = wb_.simulation();
  if (!sim || recorder_) return;
  try {
    std::error_code ec;
    fs::create_directories(root_, ec);
    std::string dir = NewFolder(root_, "");
    auto rec = std::make_unique<SimRecorder>(*sim);
    RecordingInfo info;
    info.scene = sim->scene().desc().source_path;
    info.attributes["source"] = "gui";
    SimRecorderOptions opt;
    opt.writer.sync_to_disk = false;
    rec->create(dir, info, opt);
    rec->start();
    rec->mark("record start");
    recorder_ = std::move(rec);
    last_dir_ = dir;
    video_frames_ = 0;
    if (record_video_) {
      VideoWriterOptions vo;
      vo.own_context = false;  // the GUI's GL context is current
      vo.width = 960;
      vo.height = 540;
      video_ = std::make_unique<VideoWriter>(dir + "/video", vo);
      video_next_t_ = sim->world().time();
      captureVideoFrame();
    }
    wb_.post(Message::kInfo, "recording into " + dir + (record_video_ ? " (with video)" : ""));
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  refresh();
}

void RecordingPanel::captureVideoFrame() {
  Simulation* sim = wb_.simulation();
  if (!video_ || !sim) return;
  // every 1/30 s of simulated time, seen from the view's camera
  if (sim->world().time() + 1e-9 < video_next_t_) return;
  video_->addFrame(*sim, &wb_.camera());
  video_frames_ = video_->frames();
  video_next_t_ += 1.0 / 30.0;
}

void RecordingPanel::stopRecording() {
  if (!recorder_) return;
  if (video_) {
    const bool ok = video_->close();
    wb_.post(ok ? Message::kInfo : Message::kWarning,
             std::to_string(video_->frames()) + " video frames in " + last_dir_ + "/video" +
                 (ok && video_->frames() > 0 ? " (video.mp4)" : " (PNG frames; ffmpeg failed or is missing)"));
    video_.reset();
  }
  try {
    recorder_->mark("record stop");
    recorder_->close();
    wb_.post(Message::kInfo, "recorded " + std::to_string(recorder_->rowsRecorded()) + " steps into " + last_dir_);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
  recorder_.reset();
  refresh();
}

void RecordingPanel::openSelected() {
  if (selected_ < 0 || selected_ >= int(entries_.size())) return;
  try {
    auto rec = std::make_unique<Recording>(Recording::Open(entries_[size_t(selected_)].path));
    if (rec->truncated()) wb_.post(Message::kWarning, rec->truncationMessage());
    int ti = ReferenceStream(*rec);
    if (ti < 0 || rec->data(ti).rows() == 0) ThrowUserError(rec->dir(), "", "the recording holds no samples");
    robot_streams_.clear();
    if (Simulation* sim = wb_.simulation()) {
      for (int r = 0; r < sim->numRobots(); ++r) {
        int s = rec->findStream("joint_positions." + sim->robot(r).desc.name);
        if (s >= 0 && int(rec->stream(s).columns.size()) == sim->robot(r).model.numDofs())
          robot_streams_.emplace_back(r, s);
      }
      sim->control().pause();
    }
    if (robot_streams_.empty())
      wb_.post(Message::kWarning, rec->dir() + ": no joint_positions stream matches a robot of this scene");
    const StreamData& t = rec->data(ti);
    t_begin_ = t(0, 0);
    t_end_ = t(t.rows() - 1, 0);
    opened_ = std::move(rec);
    playing_ = false;
    showRow(0);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

void RecordingPanel::showRow(long row) {
  if (!opened_) return;
  const StreamData& t = opened_->data(ReferenceStream(*opened_));
  row_ = std::clamp<long>(row, 0, long(t.rows()) - 1);
  playhead_ = t(row_, 0);
  Simulation* sim = wb_.simulation();
  if (!sim) return;
  for (const auto& [robot, stream] : robot_streams_) {
    const StreamData& q = opened_->data(stream);
    if (row_ >= q.rows()) continue;
    Eigen::VectorXd v = q.row(row_).transpose();
    sim->setJointPositions(robot, v);
  }
}

void RecordingPanel::draw() {
  Simulation* sim = wb_.simulation();
  // ---- record / stop ----
  if (!recorder_) {
    if (!sim) ImGui::BeginDisabled();
    if (ImGui::Button("Record")) wb_.enqueue([this] { startRecording(); });
    remember("Record");
    if (!sim) ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::Checkbox("video", &record_video_);
    remember("video");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("also record the 3D view: PNG frames and video.mp4 (ffmpeg)");
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("into %s/<timestamp>", root_.c_str());
    ImGui::PopTextWrapPos();
  } else {
    if (ImGui::Button("Stop")) wb_.enqueue([this] { stopRecording(); });
    remember("Stop");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.4f, 0.35f, 1), "REC %.2f s", recorder_->recordedSeconds());
    if (video_) {
      ImGui::SameLine();
      ImGui::TextDisabled("video: %d frames", video_frames_);
      wb_.enqueue([this] { captureVideoFrame(); });
    }
    ImGui::TextDisabled("%s", last_dir_.c_str());
  }
  ImGui::Separator();
  drawBrowser();
  if (opened_) {
    ImGui::Separator();
    drawPlayback();
  }
  ImGui::Separator();
  drawScript();
}

void RecordingPanel::drawBrowser() {
  ImGui::Text("Recordings");
  ImGui::SameLine();
  if (ImGui::SmallButton("Refresh")) refresh();
  remember("Refresh");
  if (ImGui::BeginListBox("##recordings", ImVec2(-1, 110))) {
    for (size_t i = 0; i < entries_.size(); ++i) {
      const RecordingEntry& e = entries_[i];
      char label[512];
      std::snprintf(label, sizeof label, "%s  %.2f s%s%s", e.name.c_str(), e.duration_s,
                    e.complete ? "" : "  (incomplete)", e.readable ? "" : "  (unreadable)");
      if (ImGui::Selectable(label, selected_ == int(i))) {
        selected_ = int(i);
        confirm_delete_ = false;
        std::snprintf(rename_buf_, sizeof rename_buf_, "%s", e.name.c_str());
      }
      remember("item:" + e.name);
    }
    ImGui::EndListBox();
  }
  const bool have = selected_ >= 0 && selected_ < int(entries_.size());
  if (!have) ImGui::BeginDisabled();
  if (ImGui::Button("Open")) wb_.enqueue([this] { openSelected(); });
  remember("Open");
  ImGui::SameLine();
  if (ImGui::Button("Delete")) confirm_delete_ = true;
  remember("Delete");
  ImGui::SetNextItemWidth(160);
  ImGui::InputText("##rename", rename_buf_, sizeof rename_buf_);
  remember("rename field");
  ImGui::SameLine();
  if (ImGui::Button("Rename") && have) {
    const RecordingEntry e = entries_[size_t(selected_)];
    std::string to = rename_buf_;
    fs::path target = fs::path(root_) / to;
    if (to.empty() || to.find('/') != std::string::npos || to == "." || to == "..") {
      wb_.post(Message::kError, "rename: '" + to + "' is not a folder name; use letters, digits, - and _");
    } else if (tb::Exists(target)) {
      wb_.post(Message::kError, "rename: " + target.string() + " exists; choose another name");
    } else if (recorder_ && fs::equivalent(e.path, last_dir_)) {
      wb_.post(Message::kError, "rename: stop the recording first");
    } else {
      std::error_code ec;
      fs::rename(e.path, target, ec);
      if (ec) wb_.post(Message::kError, "rename: " + e.path + ": " + ec.message());
      entries_[size_t(selected_)].name = to;  // keep it selected after the refresh
      refresh();
    }
  }
  remember("Rename");
  if (!have) ImGui::EndDisabled();
  if (have && confirm_delete_) {
    const RecordingEntry e = entries_[size_t(selected_)];
    ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "Delete %s for good?", e.name.c_str());
    if (ImGui::Button("Yes, delete")) {
      if (recorder_ && fs::equivalent(e.path, last_dir_)) {
        wb_.post(Message::kError, "delete: stop the recording first");
      } else {
        if (opened_ && fs::equivalent(opened_->dir(), e.path)) opened_.reset();
        std::error_code ec;
        fs::remove_all(e.path, ec);
        if (ec) wb_.post(Message::kError, "delete: " + e.path + ": " + ec.message());
        selected_ = -1;
        refresh();
      }
      confirm_delete_ = false;
    }
    remember("Yes, delete");
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) confirm_delete_ = false;
    remember("Cancel");
  }
}

void RecordingPanel::drawPlayback() {
  ImGui::Text("Replay: %s", fs::path(opened_->dir()).filename().string().c_str());
  if (ImGui::Button(playing_ ? "Pause" : "Play")) {
    playing_ = !playing_;
    if (playing_ && row_ >= 0 && playhead_ >= t_end_) wb_.enqueue([this] { showRow(0); });
  }
  remember(playing_ ? "Pause" : "Play");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  ImGui::SliderFloat("speed", &speed_, 0.1f, 4.0f, "%.2fx", ImGuiSliderFlags_Logarithmic);
  remember("speed");
  ImGui::SameLine();
  if (ImGui::SmallButton("Close")) {
    opened_.reset();
    playing_ = false;
    return;
  }
  remember("Close");
  float t = float(playhead_);
  ImGui::SetNextItemWidth(-1);
  const bool scrubbed = ImGui::SliderFloat("##timeline", &t, float(t_begin_), float(t_end_), "%.3f s");
  remember("timeline");
  const StreamData& times = opened_->data(ReferenceStream(*opened_));
  auto row_at = [&times](double tt) {
    // last row at or before tt
    long lo = 0, hi = long(times.rows()) - 1;
    if (tt <= times(0, 0)) return 0L;
    while (lo < hi) {
      long mid = (lo + hi + 1) / 2;
      if (times(mid, 0) <= tt + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  };
  if (scrubbed) {
    playing_ = false;
    long row = row_at(double(t));
    wb_.enqueue([this, row] { showRow(row); });
  } else if (playing_) {
    double next = playhead_ + double(ImGui::GetIO().DeltaTime) * speed_;
    if (next >= t_end_) {
      next = t_end_;
      playing_ = false;
    }
    long row = row_at(next);
    wb_.enqueue([this, row] { showRow(row); });
  }
  ImGui::TextDisabled("row %ld of %ld, %zu robot stream(s)", row_ + 1, long(times.rows()), robot_streams_.size());
}

void RecordingPanel::drawScript() {
  ImGui::Text("Run script");
  ImGui::SetNextItemWidth(-1);
  ImGui::InputText("##script", script_buf_, sizeof script_buf_);
  remember("script field");
  if (session_) {
    ImGui::ProgressBar(float(session_->progress()));
    if (ImGui::Button("Stop script")) wb_.enqueue([this] { finishScript(); });
    remember("Stop script");
    if (session_ && session_->done()) wb_.enqueue([this] { finishScript(); });
  } else {
    if (!wb_.simulation()) ImGui::BeginDisabled();
    if (ImGui::Button("Run script")) wb_.enqueue([this] { startScript(); });
    remember("Run script");
    if (!wb_.simulation()) ImGui::EndDisabled();
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("drives this scene, records into %s/", root_.c_str());
    ImGui::PopTextWrapPos();
  }
}

void RecordingPanel::startScript() {
  Simulation* sim = wb_.simulation();
  if (!sim || session_) return;
  try {
    std::vector<ReplayScript> runs = LoadReplayScript(script_buf_);
    if (runs.size() > 1)
      wb_.post(Message::kInfo, "the script has " + std::to_string(runs.size()) +
                                   " sweep points; running point 0 here (use `teachbench replay` for all)");
    std::error_code ec;
    fs::create_directories(root_, ec);
    RecordingWriterOptions wo;
    wo.sync_to_disk = false;
    session_ = std::make_unique<TaskSession>(*sim, runs[0].makeTask(),
                                             ScriptRecording(runs[0], NewFolder(root_, runs[0].runName() + "-"), wo),
                                             runs[0].duration_s);
    last_dir_ = session_->recorder() ? session_->recorder()->dir() : "";
    opened_.reset();
    sim->control().run();
    wb_.post(Message::kInfo, "running " + runs[0].runName() + " into " + last_dir_);
  } catch (const UserError& e) {
    session_.reset();
    wb_.post(Message::kError, e.what());
  }
  refresh();
}

void RecordingPanel::finishScript() {
  if (!session_) return;
  session_->finish();
  if (Simulation* sim = wb_.simulation()) sim->control().pause();
  std::string rms;
  if (SimRecorder* r = session_->recorder()) rms = ", RMS tracking error " + std::to_string(r->rmsTrackingError()) + " rad";
  const std::string failure = session_->task().failure();
  if (!failure.empty()) wb_.post(Message::kError, "script failed: " + failure + " (recorded in " + last_dir_ + ")");
  else wb_.post(Message::kInfo, "script finished: " + last_dir_ + rms);
  session_.reset();
  refresh();
}

std::unique_ptr<Panel> MakeRecordingPanel(Workbench& workbench) { return std::make_unique<RecordingPanel>(workbench); }

}  // namespace tb
