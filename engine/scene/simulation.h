// A running scene: the loaded SceneRuntime plus the physics World, the robots
// loaded from their URDFs, pacing (run, pause, single step, speed) and
// kinesthetic dragging. The GUI, the `sim` command and scripted replays all
// drive this one object.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/model/kinematics.h"
#include "engine/model/mesh_loader.h"
#include "engine/model/robot_model.h"
#include "engine/physics/step_control.h"
#include "engine/physics/world.h"
#include "engine/scene/draw_list.h"
#include "engine/scene/scene_runtime.h"

namespace tb {

struct SimulationOptions {
  double timestep = 0.001;       // s
  double drag_stiffness = 200.0; // 1/s^2: spring force = stiffness * mass * offset
  bool collision_bits = true;    // WorldOptions::collision_bits (off: benchmarks' baseline)
  bool split_spaces = true;      // WorldOptions::split_spaces (off: benchmarks' baseline)
  // WorldOptions::stepper (kOde: benchmarks' baseline). The scene's own
  // "stepper" replaces kAuto; a given kJointSpace or kOde wins over the scene's.
  Stepper stepper = Stepper::kAuto;
  LcpOptions contact_solver;     // WorldOptions::contact_solver
};

// The solver's counts as a JSON object: {"stepper": "joint_space"|"ode",
// "solves", "unconverged", "worst_residual", "fallbacks", "sweeps_per_solve",
// "max_sweeps", "max_rows", "joint_space_steps", "ode_steps"} (the issue's
// "physics" object of `sim --json`).
std::string SolverStatsJson(const World& world);

struct SimRobot {
  RobotDesc desc;
  RobotModel model;
  int world_index = -1;
  std::vector<int> link_pick;   // link -> pick id
  std::vector<std::vector<int>> visual_mesh;  // link -> visual -> mesh id
};

// What a pick id refers to.
struct PickTarget {
  int robot = -1, link = -1;   // a robot link
  BodyId body = -1;            // its physics body (or the object's)
};

// Contact statistics between two groups accumulated over steps.
struct GroupPairStats {
  std::string group_a, group_b;
  int steps_in_contact = 0;
  double max_force = 0, sum_force = 0;  // N, of per-step totals
};

class Simulation {
 public:
  // Loads robots (URDF) and builds the world. Throws UserError for bad files.
  explicit Simulation(SceneDesc desc, const SimulationOptions& options = SimulationOptions());
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  SceneRuntime& scene() { return *scene_; }
  const SceneRuntime& scene() const { return *scene_; }
  World& world() { return *world_; }
  const World& world() const { return *world_; }
  StepControl& control() { return control_; }
  const StepControl& control() const { return control_; }
  int numRobots() const { return int(robots_.size()); }
  SimRobot& robot(int i) { return robots_[size_t(i)]; }
  const SimRobot& robot(int i) const { return robots_[size_t(i)]; }
  int findRobot(const std::string& name) const;

  // Runs what the pacing allows for `wall_dt` seconds of real time; returns steps run.
  int advance(double wall_dt);
  // One physics step regardless of pacing (scripts, tests).
  StepStatus step();
  // Rebuilds the world at the scene's initial state.
  void reset();

  // Robot links and dynamic objects at their current poses, plus static items.
  void appendDrawList(DrawList& out, bool draw_contacts) const;
  PickTarget pickTarget(int pick_id) const;

  // Kinesthetic dragging. While running, a spring-damper pulls the grabbed
  // point towards the target through the physics; while paused, IK moves the
  // arm so the grabbed point follows the target.
  bool beginDrag(int pick_id, const Eigen::Vector3d& world_point);
  void dragTo(const Eigen::Vector3d& target);
  void endDrag();
  bool dragging() const { return drag_.active; }
  // The twist gesture: turns the joint nearest the grabbed link whose axis
  // runs along the link (grabbing a forearm or a hand turns the wrist yaw, an
  // upper arm the elbow yaw) by `angle_rad`, within its limits. Returns the
  // dof turned, -1 when none fits. Sets the joints directly (paused or not).
  int twistDrag(double angle_rad);
  // The dof twistDrag() turns for the grabbed link (-1: none, or no drag).
  int twistDof() const;
  Eigen::Vector3d dragPoint() const;   // grabbed point, world
  Eigen::Vector3d dragTarget() const { return drag_.target; }
  int dragRobot() const { return drag_.robot; }

  // Sets joint values directly (holding pose: targets follow).
  void setJointPositions(int robot, const Eigen::VectorXd& q);
  const std::vector<GroupPairStats>& contactStats() const { return stats_; }

  // Hooks run around every physics step (controllers set joint targets before
  // it; recorders read the state after it). Ids stay valid until removed.
  using StepHook = std::function<void(Simulation&)>;
  int addController(StepHook hook);
  int addObserver(StepHook hook);
  void removeHook(int id);
  std::string statusMessage() const;

  // Who steps this world ("joint_space" or "ode"; decided when it was built)
  // and, when the scene's "auto" rule handed it to ODE, why, naming the body:
  // "scene 'bed_bathing': body 'sponge' is free: the whole world steps in ODE"
  // (else ""). Callers say it once (stderr, the status bar).
  const char* stepperName() const;
  std::string stepperNote() const;
  // Chooses the stepper (SimulationOptions::stepper; kAuto: the scene's) and
  // rebuilds the world at the scene's initial state, as reset(). A choice
  // the scene cannot honour throws UserError with the reason and leaves the
  // simulation as it was (rebuilt with the old choice).
  void setStepper(Stepper stepper);
  Stepper stepperChoice() const { return options_.stepper; }

 private:
  void build();
  void accumulateContacts();

  SceneDesc desc_;
  SimulationOptions options_;
  std::unique_ptr<SceneRuntime> scene_;
  std::unique_ptr<World> world_;
  StepControl control_;
  MeshCache mesh_cache_;
  std::vector<SimRobot> robots_;
  std::vector<BodyId> object_bodies_;   // per scene object
  std::vector<int> object_pick_;        // per scene object
  std::vector<GroupPairStats> stats_;
  struct Drag {
    bool active = false;
    int robot = -1, link = -1;
    BodyId body = -1;
    Eigen::Vector3d local_point = Eigen::Vector3d::Zero();  // in the link (or body) frame
    Eigen::Vector3d target = Eigen::Vector3d::Zero();
  } drag_;
  std::unique_ptr<IkSolver> drag_ik_;
  std::unique_ptr<IkSolver> drag_ik_restarts_;  // the same with restarts: when the seed stalls at a limit
  struct Hook {
    int id;
    bool controller;
    StepHook fn;
  };
  std::vector<Hook> hooks_;
  int next_hook_id_ = 1;
  Eigen::VectorXd drag_q_;
};

}  // namespace tb
