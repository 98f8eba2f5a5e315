// Records a running Simulation into a recording folder: attached as a step
// observer, it appends time, joint positions/velocities/targets, tracking
// error per robot, chosen link poses and contact forces per group pair after
// every (or every N-th) physics step, plus event markers and workflow streams
// added by callers. Rows go through RecordingWriter's buffered background
// writer, so recording every 1 ms step costs a few copies per step.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/recording/recording_types.h"
#include "engine/recording/recording_writer.h"
#include "engine/scene/simulation.h"

namespace tb {

// Names of the built-in stream categories (the "record" list of a script).
// "time" is always recorded: it is the reference every exporter aligns to.
inline constexpr const char* kBuiltinStreamCategories[] = {
    "time", "joint_positions", "joint_velocities", "joint_targets", "tracking_error",
    "link_poses", "contact_forces", "markers"};

// True when `name` is one of kBuiltinStreamCategories.
bool IsBuiltinStreamCategory(const std::string& name);

struct SimRecorderOptions {
  // Categories to record; empty = all. Per-robot categories become streams
  // "<category>.<robot>" (e.g. "joint_positions.sawyer").
  std::vector<std::string> categories;
  // Link poses as "robot/link"; empty = the last link of every robot (the tool).
  std::vector<std::string> links;
  // Contact group pairs whose total force is recorded; empty = the default
  // pairs {tool, person}, {robot, person}, {tool, bed}, {robot, bed}.
  std::vector<std::pair<std::string, std::string>> contact_pairs;
  // Record after every this many physics steps (1 = every step).
  int every_steps = 1;
  RecordingWriterOptions writer;
};

// Usage: SimRecorder rec(sim); rec.create(dir, info, options);
// rec.addStream(...) for workflow streams; rec.start(); ... sim.step() ...;
// rec.mark("frame confirmed"); rec.close(). All calls from the simulation's thread.
class SimRecorder {
 public:
  // Fills `row` (columns values) for a workflow stream at each recorded step.
  using RowFill = std::function<void(const Simulation& sim, double* row)>;

  explicit SimRecorder(Simulation& sim);
  // Detaches from the simulation; without close() the recording stays
  // flushed but marked incomplete.
  ~SimRecorder();
  SimRecorder(const SimRecorder&) = delete;
  SimRecorder& operator=(const SimRecorder&) = delete;

  // Prepares the folder and declares the built-in streams. The simulation's
  // physics rate and the record rate go into info.rates_hz. Throws UserError
  // for an unknown category, link ("robot/link") or a folder that cannot be used.
  void create(const std::string& dir, RecordingInfo info, const SimRecorderOptions& options = {});

  // A workflow-specific stream sampled with the built-in ones: `fill` is
  // called at every recorded step. Before start(). Returns its id.
  int addStream(const std::string& name, StreamKind kind, const std::vector<std::string>& columns,
                const std::vector<std::string>& units, RowFill fill);
  // An irregular stream the caller appends to with append() (give column 0
  // "t" [s]). Before start(). Returns its id.
  int addEventStream(const std::string& name, StreamKind kind, const std::vector<std::string>& columns,
                     const std::vector<std::string>& units);
  void append(int stream, const double* row);

  // Writes meta.json (incomplete), starts the writer and attaches the observer.
  void start();
  // Records an event marker at the current simulation time.
  void mark(std::string_view text);
  // Detaches, flushes and marks the recording complete. Idempotent.
  void close();
  bool recording() const { return hook_ >= 0; }
  // The simulation was destroyed under the recorder (the GUI opened another
  // scene): forget the hook without touching it and close the recording.
  void orphan();

  // Whether the tracking error is recorded (the "tracking_error" category).
  bool tracksError() const {
    for (const RobotStreams& r : robots_)
      if (r.error >= 0) return true;
    return false;
  }
  // Tracking error (target - measured, every recorded joint sample) so far.
  double rmsTrackingError() const;   // rad (or m)
  double maxTrackingError() const;   // rad (or m), largest |error|
  int64_t rowsRecorded() const { return rows_; }
  double recordedSeconds() const { return last_t_ - first_t_; }
  RecordingWriter& writer() { return writer_; }
  const std::string& dir() const { return writer_.dir(); }

 private:
  void observe(const Simulation& sim);

  Simulation& sim_;
  RecordingWriter writer_;
  SimRecorderOptions options_;
  bool created_ = false, started_ = false, closed_ = false, orphaned_ = false;
  int hook_ = -1;
  int64_t step_counter_ = 0, rows_ = 0;
  double first_t_ = 0, last_t_ = 0;
  double err_sq_sum_ = 0, err_max_ = 0;
  int64_t err_count_ = 0;

  struct RobotStreams {
    int robot = -1;  // simulation robot index
    int q = -1, qd = -1, target = -1, error = -1;  // stream ids or -1
  };
  struct LinkRef {
    int robot = -1, link = -1;
  };
  struct PairRef {
    GroupId a = -1, b = -1;
  };
  int time_stream_ = -1, pose_stream_ = -1, contact_stream_ = -1;
  std::vector<RobotStreams> robots_;
  std::vector<LinkRef> links_;
  std::vector<std::pair<std::string, std::string>> pair_names_;
  std::vector<PairRef> pairs_;
  struct Custom {
    int id;
    RowFill fill;
  };
  std::vector<Custom> custom_;
  std::vector<double> row_;  // scratch row, sized at start()
};

}  // namespace tb
