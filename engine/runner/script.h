// Replay scripts: versioned JSON files that describe a headless session (the
// scene, seed, duration, what drives the robot, which streams to record, what
// to export, and an optional parameter sweep). The driver block names the
// task type ("joint_trajectory", "dmp_bed_bathing", ...) from a registry.
//
//   {"version": 1, "scene": "bed_bathing", "seed": 0, "duration_s": 10, "timestep": 0.001,
//    "driver": {"type": "joint_trajectory", "robot": "sawyer", "csv": "../trajectories/x.csv",
//               "sample_period_ms": 22, "interpolate": false, "time_scale": 1},
//    "record": ["time", "joint_positions", ...], "record_every_steps": 1,
//    "links": ["sawyer/tool_cloth"], "contact_pairs": [["tool", "person"]],
//    "export": [{"format": "csv", "path": "export/csv"}],
//    "sweep": {"driver.time_scale": [1.5, 2, 3]}}
//
// Paths in a script are relative to the script's folder (scene: then a
// bundled scene name). See docs/replay.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/physics/stepper.h"
#include "engine/core/json_reader.h"
#include "engine/recording/export.h"
#include "engine/runner/task.h"
#include "engine/scene/simulation.h"

namespace tb {

inline constexpr int kScriptVersion = 1;

class SimRecorder;

// One JSON object of a script (e.g. the driver block): the one JSON reader's
// view (engine/core/json_reader.h), whose typed getters throw UserError
// "FILE: line 4: driver.csv: expected a string, got number 3" and remember
// which keys were read, so finish() can refuse unknown ones.
using ScriptBlock = JsonValue;

// A block's keys as a task names them in messages: the script file and "line
// 4: driver.tau".
ConfigSource BlockSource(const ScriptBlock& block);

// A script's "driver" block names a task type and its settings; the driver
// factory of that type builds the Task (engine/runner/task.h). It must read
// every key it accepts (finish() is called afterwards) and throw UserError for
// bad values, so a bad script fails when it is loaded, before any run.
using DriverFactory = std::function<std::unique_ptr<Task>(const ScriptBlock& block)>;
// Adds or replaces a driver type ("joint_trajectory" is built in; the
// workflows register theirs with RegisterWorkflows()).
void RegisterReplayDriver(const std::string& type, DriverFactory factory);
std::vector<std::string> ReplayDriverTypes();

struct ScriptExport {
  ExportFormat format = ExportFormat::kCsv;
  std::string path;  // relative to the run's output folder
};

struct PreparedTask;  // script.cc

// One run of a script: a sweep point applied (or the script itself).
struct ReplayScript {
  std::string file;          // the script file
  std::string name;          // file stem, e.g. "joint_replay"
  int sweep_index = 0;       // 0 when there is no sweep
  int sweep_count = 1;
  std::vector<std::pair<std::string, std::string>> sweep_values;  // key -> value (JSON text)
  std::string scene_path;    // resolved scene file
  uint64_t seed = 0;
  // > 0: run this long (or until the task finishes); 0: the task's own length
  // (until it finishes, for tasks that end by themselves).
  double duration_s = 0;
  double timestep = 0.001;   // s
  Stepper stepper = Stepper::kAuto;  // "stepper": auto | joint_space | ode (WorldOptions::stepper)
  std::string driver_type;
  std::string driver_json;   // the driver block after the sweep was applied
  JsonValue driver;          // the same block as read (lines and key paths for messages)
  std::vector<std::string> record;  // categories; empty = all
  int record_every_steps = 1;
  std::vector<std::string> links;
  std::vector<std::pair<std::string, std::string>> contact_pairs;
  std::vector<ScriptExport> exports;
  JsonValue top;             // the script point as read (places of "links" and "contact_pairs")
  // The scene as loaded already (a built-in script that needed it to lay the
  // recording out); null: RunScript loads scene_path.
  std::shared_ptr<const SceneDesc> scene_desc;
  // Builds this point's task again (a built-in script's own; empty: the
  // registered factory of driver_type on `driver`).
  std::function<std::unique_ptr<Task>()> build;

  // "joint_replay-0": the run's folder name under --out.
  std::string runName() const;
  // The task for this run: the one built when the script was read (its
  // settings checked and its files read then, once), the first time; a new one
  // (read again) after that. Copies of a script share the prepared task.
  std::unique_ptr<Task> makeTask() const;
  // Keeps `task` as the prepared one (a built-in script builds its own).
  void setTask(std::unique_ptr<Task> task);
  // The prepared task while nobody took it, else null.
  const Task* preparedTask() const;

  std::shared_ptr<PreparedTask> prepared;
};

// Which sweep points ParseReplayScript builds: each point's task is built to
// check it (its files read); the task of a script's only point, or of the one
// point asked for, is kept for its run.
inline constexpr int kAllSweepPoints = -1;

// Reads a script and expands its sweep: one ReplayScript per sweep point (the
// cartesian product of the sweep lists, keys in alphabetical order), or one
// when there is no sweep. Validates everything, including the driver (CSV
// loaded and checked), so a bad script fails before any run starts. Throws
// UserError "FILE: KEY: what to fix".
// `point` >= 0: only that sweep point (numbered as in the whole sweep) is
// read and checked, and the result holds it alone (a worker's one run); out of
// range is a UserError naming --index.
std::vector<ReplayScript> LoadReplayScript(const std::string& path, int point = kAllSweepPoints);
// Checks the script's "links" and "contact_pairs" against the simulation built
// from its scene (the robots' links and the contact groups are known only
// then): UserError "FILE: line 9: links[0]: robot 'sawyer' has no link
// 'tool_clth'; did you mean 'sawyer/tool_cloth'?". RunScript calls it before
// the first step.
void CheckScriptNames(const ReplayScript& script, const Simulation& sim);
std::vector<ReplayScript> ParseReplayScript(const std::string& json_text, const std::string& path,
                                            int point = kAllSweepPoints);

}  // namespace tb
