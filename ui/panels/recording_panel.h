// The Recording panel: record/stop the running simulation into
// recordings/<timestamp>/, browse recordings (open, rename, delete), replay
// one in the scene with a timeline scrubber, play/pause and speed, and run a
// replay script in the GUI's simulation. Exposed (beyond the Panel factory)
// so headless tests can find its buttons and check its state.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "engine/runner/sim_recorder.h"
#include "ui/video_writer.h"
#include "ui/workbench.h"

namespace tb {

// A folder under the recordings root as the browser lists it.
struct RecordingEntry {
  std::string name;     // folder name
  std::string path;
  double duration_s = 0;
  bool complete = false;
  bool readable = true;  // meta.json parsed
};

// Lists recording folders (those holding a meta.json) under `root`, newest
// name last; duration from the time stream's rows and rate.
std::vector<RecordingEntry> ListRecordings(const std::string& root);

class RecordingPanel : public Panel {
 public:
  explicit RecordingPanel(Workbench& workbench);
  ~RecordingPanel() override;
  const char* title() const override { return "Recording"; }
  void draw() override;

  // ---- for tests and scripts ----
  void setRecordingsRoot(const std::string& root);
  const std::string& recordingsRoot() const { return root_; }
  // Screen rectangle (logical px) of a widget drawn last frame, by label:
  // "Record", "Stop", "Refresh", "Open", "Rename", "Delete", "Yes, delete",
  // "Play", "Pause", "timeline", "speed", "Run script", "item:<folder name>".
  bool widgetRect(const std::string& label, float* x0, float* y0, float* x1, float* y1) const;
  bool isRecording() const { return recorder_ != nullptr; }
  // The video of the last recording (DIR/video) and its frame count.
  int videoFrames() const { return video_frames_; }
  const std::string& lastRecordingDir() const { return last_dir_; }
  const std::vector<RecordingEntry>& entries() const { return entries_; }
  int selected() const { return selected_; }
  const Recording* opened() const { return opened_.get(); }
  double playhead() const { return playhead_; }   // s, recording time
  long playheadRow() const { return row_; }       // row of the time stream shown
  bool playing() const { return playing_; }
  bool scriptRunning() const { return session_ != nullptr; }

 private:
  void remember(const std::string& label);
  void refresh();
  void startRecording();
  void stopRecording();
  void openSelected();
  void showRow(long row);
  void drawBrowser();
  void drawPlayback();
  void drawScript();
  void startScript();
  void finishScript();

  Workbench& wb_;
  std::string root_;  // the workbench's output folder unless set
  std::unique_ptr<SimRecorder> recorder_;
  std::string last_dir_;
  // video of the 3D view while recording (the `replay --render` writer: PNG
  // frames and an MP4 through ffmpeg), a frame every 1/30 s of simulated time
  bool record_video_ = false;
  std::unique_ptr<VideoWriter> video_;
  double video_next_t_ = 0;
  int video_frames_ = 0;
  void captureVideoFrame();
  std::vector<RecordingEntry> entries_;
  int selected_ = -1;
  bool confirm_delete_ = false;
  char rename_buf_[256] = {};
  std::unique_ptr<Recording> opened_;
  std::vector<std::pair<int, int>> robot_streams_;  // (sim robot, stream index)
  double playhead_ = 0, t_begin_ = 0, t_end_ = 0;
  long row_ = -1;
  bool playing_ = false;
  float speed_ = 1.0f;
  char script_buf_[1024] = "";
  std::unique_ptr<TaskSession> session_;
  std::map<std::string, std::vector<float>> rects_;
};

}  // namespace tb
