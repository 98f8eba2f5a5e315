// A Task is one workflow's work on a running Simulation: what moves the robots
// each step, what it measures, which streams it adds to the recording, and
// when it is done. Every workflow has one (engine/workflows/<name>/task.h);
// the one runner (runner.h) runs any of them, interactively in the GUI or
// headless from `teachbench replay` and the workflow commands, with the one
// SimRecorder, so a run records the same streams whoever started it.
//
// Lifecycle, all on the simulation's thread:
//   adjustScene(desc)     headless runs only: before the Simulation is built
//   attach(sim)           binds to the scene (robots, links, person); throws UserError
//   declareStreams(rec)   when recording: adds the task's own streams
//   control(sim, t)       before every physics step (t: s since the task started)
//   observe(sim)          after every physics step
//   finished() / failure()  polled after each step; the run ends on either
//   summaryJson()         the task's metrics, into summary.json and the CLI
//   orphan()              the simulation was destroyed under the task (GUI)
#pragma once

#include <functional>
#include <string>

#include "engine/scene/scene.h"
#include "engine/scene/simulation.h"

namespace tb {

class SimRecorder;

// Where a task's settings came from, for its messages: the file (a script, or
// the command, "teachbench dmp run") and each key's place in it ("line 3:
// driver.tau" in a script, "--tau" on the command line). A task checks its
// settings once, when it is built, and names them through this.
struct ConfigSource {
  std::string file;
  std::function<std::string(const std::string& key)> place;  // empty: the key itself
  std::string at(const std::string& key) const { return place ? place(key) : key; }
};

class Task {
 public:
  virtual ~Task() = default;

  // Scene changes the task's settings imply (e.g. the person's arm pose), for
  // runs that build their own simulation. The GUI runs tasks on the scene as
  // it was opened and does not call this.
  virtual void adjustScene(SceneDesc& /*desc*/) const {}
  // Binds the task to the simulation before the first step. Throws UserError
  // (naming the file and key that chose the robot, link or person) when the
  // scene does not fit.
  virtual void attach(Simulation& sim) = 0;
  // Adds the task's streams (SimRecorder::addStream / addEventStream) and
  // keeps the recorder for events and markers. Called after attach(), before
  // the recording starts; not called when nothing is recorded.
  virtual void declareStreams(SimRecorder& /*recorder*/) {}
  // Sets joint targets for the physics step that starts `t` seconds after the
  // task started.
  virtual void control(Simulation& sim, double t) = 0;
  // Reads the state after each physics step (contacts, forces, markers).
  virtual void observe(const Simulation& /*sim*/) {}

  // The task's natural length (s). Before attach() it may be an estimate (0
  // when unknown); after attach() it is the planned length.
  virtual double duration() const { return 0.0; }
  // True for tasks that end by themselves (finished()); the runner then runs
  // until they finish, with a safety cap of 2 x duration() + 10 s, instead of
  // exactly duration().
  virtual bool endsByItself() const { return false; }
  virtual bool finished() const { return false; }
  // Why the task failed ("" when it did not); a failed task ends the run with
  // that status and a non-zero exit.
  virtual std::string failure() const { return {}; }
  // The task's results as a JSON object text ("" for none): summary.json's
  // "driver" key, the workflow command's --json.
  virtual std::string summaryJson() const { return {}; }
  // The simulation was destroyed under the task (another scene opened in the
  // GUI): forget it without touching it.
  virtual void orphan() {}
};

}  // namespace tb
