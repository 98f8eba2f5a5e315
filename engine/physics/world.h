// The rigid-body simulation of a scene: one World owns every ODE handle (world,
// space, contact joints, trimesh data) and steps bodies and robots at a fixed
// timestep with PD joint servos, gravity compensation, a drag spring and
// per-group contact forces. ODE types never leave world.cc.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/mesh.h"
#include "engine/model/robot_model.h"
#include "engine/physics/lcp.h"
#include "engine/physics/stepper.h"

namespace tb {

// Contact groups a world holds at most (its group-pair table is square).
inline constexpr int kMaxContactGroups = 4096;

// Every rigid body (standalone, robot body, static geometry such as the
// ground or the bed) has a dense id in creation order.
using BodyId = int;
// Interned contact-group name ("person", "tool", "robot", "ground", ...).
using GroupId = int;

// Contact surface parameters, applied to every contact.
struct ContactParams {
  double mu = 0.8;         // Coulomb friction (friction pyramid, dContactApprox1)
  double soft_erp = 0.2;   // fraction of penetration corrected per step
  double soft_cfm = 1e-5;  // constraint softness (m/N scaled by 1/dt)
  double bounce = 0.0;     // restitution 0..1
};

// How ODE steps the world when it does (the `ode` stepper below): kDirect is
// ODE's dWorldStep (Dantzig LCP, exact for small systems, accurate contact
// forces). kQuick is dWorldQuickStep (iterative, O(n) but forces and
// settling are approximate, and it reorders constraints with ODE's global
// random generator, so two worlds stepped in one process can differ).
// Default kDirect: determinism and accurate forces matter more here.
enum class OdeStep { kDirect, kQuick };


struct WorldOptions {
  double timestep = 0.001;                             // s
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s^2
  ContactParams contact;
  int max_contacts_per_pair = 4;    // per geom pair per step
  int max_contacts = 1024;          // per step; further contacts are dropped and counted
  double max_linear_speed = 100.0;  // m/s; faster means diverged
  double max_angular_speed = 1000.0;  // rad/s; faster means diverged
  double erp = 0.2;                 // joint error reduction per step
  double cfm = 1e-9;                // joint constraint force mixing
  double contact_surface_layer = 1e-4;  // m of allowed resting penetration (less jitter)
  OdeStep ode_step = OdeStep::kDirect;
  int quick_iterations = 50;        // kQuick only
  // ODE category/collide bits so pairs that can never make a contact (static
  // or kinematic against static or kinematic, two links of one robot without
  // self-collision) are rejected before their bounding boxes are compared.
  // The same contacts in the same order as without (off: the benchmark's
  // baseline).
  bool collision_bits = true;
  // Static, kinematic and dynamic geoms in ODE spaces of their own: each step
  // tests the dynamic geoms among themselves and against the other two spaces
  // (static-static and kinematic-kinematic pairs are never visited), and the
  // candidate pairs are handled in a canonical order (by creation) rather
  // than in the order ODE's one simple space keeps, which changes as geoms
  // move. Off: one simple space (the benchmark's baseline).
  bool split_spaces = true;
  // Fixed-base robots stepped in joint coordinates (engine/physics/joint_space:
  // the mass matrix instead of 5 constraint rows per hinge; contacts, stops
  // and teach friction still solved as an LCP on forces, as dWorldStep does)
  // when they are the world's only dynamic bodies (kAuto) or always
  // (kJointSpace: a world that cannot is refused by prepare() and diverges
  // with the reason at a step). A world with a free dynamic body, a floating
  // base or a spring-damper wrist is stepped by ODE whole, as with kOde (the
  // benchmarks' baseline). ode_step kQuick implies ODE.
  Stepper stepper = Stepper::kAuto;
  // The joint-space step's LCP (contacts, stops, friction): warm-started
  // projected Gauss-Seidel to a stated residual with a small sweep cap, then
  // Dantzig pivoting for a solve the cap did not converge (lcp.h). Every
  // solve is counted (World::solverStats), a non-converged one too.
  LcpOptions contact_solver;
  // Rows of the joint-space LCP a step may hold (3 per contact, 1 per joint
  // at a stop or under teach friction); reserved with the world's
  // joint-space state, so stepping never allocates. A step that needs more
  // diverges with a message saying so.
  int max_constraint_rows = 512;
};

// What the world's steps did (World::solverStats): which stepper ran, and
// the joint-space LCP solves' convergence.
struct SolverStats {
  uint64_t joint_space_steps = 0;  // steps taken in joint coordinates
  uint64_t ode_steps = 0;          // steps taken by ODE (dWorldStep / dWorldQuickStep)
  uint64_t solves = 0;             // joint-space LCP solves (steps with constraint rows)
  uint64_t unconverged = 0;        // of them, ended above the tolerance (applied as they were)
  uint64_t fallbacks = 0;          // of them, Gauss-Seidel hit its cap and Dantzig ran
  uint64_t sweeps = 0;             // Gauss-Seidel sweeps, summed
  int max_sweeps = 0;              // the most in one solve
  int max_rows = 0;                // the most rows in one solve
  double worst_residual = 0.0;     // the largest final projected residual (m/s^2 or rad/s^2)
};

// kStatic: fixed geometry with no ODE body (ground, bed, a person fixed in
// place); kKinematic: moved only by setBodyPose/setBodyVelocity, pushes
// dynamic bodies but is never pushed; kDynamic: simulated.
enum class BodyType { kDynamic, kKinematic, kStatic };

// A collision shape: the geometry (in the body frame) plus, for meshes, the
// triangles the caller already loaded (copied into the World, scaled by
// geometry.mesh_scale; the World never reads files). Debian's ODE is built
// without libccd, so cylinder-cylinder and cylinder-capsule pairs produce no
// contacts; prefer capsules for limbs and links.
struct CollisionShape {
  Geometry geometry;
  const MeshData* mesh = nullptr;
};

struct BodySpec {
  std::string name;
  std::string group = "default";
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // body frame in world
  BodyType type = BodyType::kDynamic;
  double mass = 1.0;                                    // kg (dynamic only)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        // m, body frame
  // kg m^2 about com in body axes; all-zero means "uniform density over the
  // shapes" (meshes count as their bounding box), com then from the shapes too.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  std::vector<CollisionShape> shapes;
};

struct RobotOptions {
  std::string group = "robot";  // contact group of every link...
  std::vector<std::pair<std::string, std::string>> link_groups;  // ...except these (link, group)
  bool fixed_base = true;       // root body kinematic (does not move) rather than dynamic
  bool self_collision = false;  // between links of this robot; adjacent links never collide
  bool gravity_compensation = true;
  bool use_visuals_without_collisions = true;  // a link without collision shapes collides with its visuals
  // Triangles for mesh geometry, by Geometry::mesh_path; null or unset means
  // the mesh geometry is skipped (counted in World::skippedShapes()).
  std::function<const MeshData*(const std::string& mesh_path)> mesh_lookup;
  double min_body_mass = 0.01;  // kg given to a massless link that moves on its own joint
  // Servo gains per dof (N m/rad and N m s/rad, or N/m and N s/m); empty means
  // defaults: kp = effort * kp_per_effort (default_kp when effort is
  // unlimited), kd critical for the subtree inertia about the axis at q0, both
  // capped so the explicit servo stays stable for the child body at the timestep.
  Eigen::VectorXd kp, kd;
  double kp_per_effort = 20.0;  // 1/rad: full effort at 0.05 rad error
  double default_kp = 100.0;
  // The URDF joint damping always acts (outside the effort limit). Teach mode
  // raises it so the arm stops within about this time after release, plus
  // optional Coulomb friction.
  double teach_settle_time = 0.2;  // s
  double teach_friction = 0.0;     // N m (or N) per joint
  // Kinematic drive (the preview physics): no joints and no servo; every link
  // body is kinematic and follows the joint targets exactly, q(t) = q_target +
  // qd_target (t - t_set) from the step after setJointTargets, so the links sit
  // at FK(q_target) at the start of that step. The body of `compliant_link`
  // (cut off its parent at a fixed joint) stays dynamic and hangs on its parent
  // body by a 6-D spring-damper (an ODE fixed joint made soft with ERP/CFM,
  // implicit and so stable at any stiffness): a wrist that gives under contact.
  bool kinematic = false;
  std::string compliant_link;       // "" = none (the whole robot kinematic)
  double wrist_stiffness = 3000.0;  // N/m along, and N m/rad about, every axis
  double wrist_damping = 40.0;      // N s/m and N m s/rad
  // The wrist as the dynamic arm itself gives it, instead of the spring
  // above: the compliant body rides on a shadow of the servoed arm (its link
  // inertias, its servo with the default gains World gives the dynamic arm at
  // `wrist_gain_timestep`; kp, kd, kp_per_effort and default_kp above apply)
  // whose only body that collides is the compliant one; the other links stay
  // kinematic at the targets. Stepped in joint space (WorldOptions::
  // joint_space) with the world; where the world steps with ODE (a free body,
  // joint_space off) the spring above takes over, on the body's own mass.
  // With the servo explicit and the world's step the gain timestep, the
  // compliant body moves exactly as the dynamic arm's would.
  bool wrist_from_arm = false;
  double wrist_gain_timestep = 0.001;  // s: the full physics' step
  bool wrist_implicit_servo = true;    // stable at steps beyond the gain timestep
  // With a compliant link: the links fixed to it up the tree that share its
  // contact group join it on the wrist (a tool of several links rides whole).
  bool compliant_whole_group = false;
};

// One contact point of the last step. The normal points from b towards a
// (moving a along it reduces the penetration); a is always a dynamic body.
struct Contact {
  BodyId body_a = -1, body_b = -1;
  GroupId group_a = -1, group_b = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   // unit, world
  double depth = 0.0;                                  // m of penetration
  Eigen::Vector3d force = Eigen::Vector3d::Zero();     // N on a (from b), world, joint feedback
  double normal_force = 0.0;                           // N, force . normal
};

// Contacts between two groups: `force` sums normal_force (N), `force_on_a`
// is the net force vector on the first-named group (N, world).
struct ContactTotal {
  double force = 0.0;
  int count = 0;
  Eigen::Vector3d force_on_a = Eigen::Vector3d::Zero();
};

enum class StepStatus { kOk, kDiverged };

class World {
 public:
  explicit World(const WorldOptions& options = WorldOptions());
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const WorldOptions& options() const;

  // ---- bodies -------------------------------------------------------------
  BodyId addBody(const BodySpec& spec);
  // Infinite static plane z = height, normal +z.
  BodyId addGroundPlane(const std::string& group = "ground", double height = 0.0);

  int numBodies() const;
  BodyId findBody(const std::string& name) const;  // -1 when absent
  const std::string& bodyName(BodyId id) const;
  GroupId bodyGroup(BodyId id) const;
  BodyType bodyType(BodyId id) const;
  double bodyMass(BodyId id) const;              // kg, 0 for static/kinematic
  int bodyRobot(BodyId id) const;                // robot index or -1
  Eigen::Isometry3d bodyPose(BodyId id) const;   // body frame (robot: the frame of its first link)
  Eigen::Vector3d pointVelocity(BodyId id, const Eigen::Vector3d& world_point) const;  // m/s
  // Standalone bodies only (throws std::invalid_argument for robot bodies):
  // teleport, zeroing the velocity of dynamic bodies.
  void setBodyPose(BodyId id, const Eigen::Isometry3d& pose);
  // Linear velocity of the body-frame origin and angular velocity (world).
  // Standalone bodies only, as setBodyPose (a robot's state is its joints').
  void setBodyVelocity(BodyId id, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular);
  // An external force (N, world) at a world point, applied during the next step only.
  void addForce(BodyId id, const Eigen::Vector3d& force, const Eigen::Vector3d& world_point);

  // ---- robots -------------------------------------------------------------
  // One body per group of links joined by fixed joints (e.g. hand + tool),
  // hinges for revolute/continuous joints, sliders for prismatic, placed at
  // the forward kinematics of q0 (size numDofs). Returns the robot index.
  int addRobot(const RobotModel& model, const Eigen::Isometry3d& base_pose,
               const Eigen::VectorXd& q0, const RobotOptions& options = RobotOptions());
  int numRobots() const;
  const RobotModel& robotModel(int robot) const;
  BodyId linkBody(int robot, int link) const;
  Eigen::Isometry3d linkPose(int robot, int link) const;
  // Joint positions (rad, unwrapped: continuous across +-pi) and rates.
  const Eigen::VectorXd& q(int robot) const;
  const Eigen::VectorXd& qd(int robot) const;
  // Motor torque (N m) or force (N) per dof in the last step: the clamped
  // servo output, or the teach-mode damping; excludes URDF damping and the
  // soft-limit spring.
  const Eigen::VectorXd& jointEfforts(int robot) const;
  void setJointTargets(int robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  void setJointTargets(int robot, const Eigen::VectorXd& q);  // qd target 0
  const Eigen::VectorXd& jointTargets(int robot) const;
  void setServoGains(int robot, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd);
  const Eigen::VectorXd& servoKp(int robot) const;
  const Eigen::VectorXd& servoKd(int robot) const;
  // Teach mode: servo off, gravity compensated, joints damped; leaving it sets
  // the targets to the current q so the arm holds where it was left.
  void setTeachMode(int robot, bool on);
  bool teachMode(int robot) const;
  // Teleports the whole robot to FK(q) (zero velocity) and sets the targets to
  // q; for posing while paused. Optionally moves the base too.
  void setRobotConfiguration(int robot, const Eigen::VectorXd& q);
  void setRobotBasePose(int robot, const Eigen::Isometry3d& base_pose);

  // ---- drag spring (MuJoCo-style perturbation) ----------------------------
  // Each step: F = m_eff * (stiffness * (target - p) - 2 sqrt(stiffness) * v_p)
  // at the grabbed point p (local_point in the body frame), m_eff the body
  // mass (robot bodies: the mass of the body and everything it carries).
  // stiffness in 1/s^2. Ignored for static and kinematic bodies.
  void setPerturbation(BodyId id, const Eigen::Vector3d& local_point,
                       const Eigen::Vector3d& target_world, double stiffness = 100.0);
  void clearPerturbation();
  bool hasPerturbation() const;
  Eigen::Vector3d perturbationPoint() const;   // grabbed point, world
  Eigen::Vector3d perturbationTarget() const;  // world

  // ---- stepping -----------------------------------------------------------
  // Collide, servo, one ODE step, read contact feedback, check divergence.
  // After kDiverged every further call returns kDiverged without stepping.
  StepStatus step();
  bool diverged() const;
  const std::string& divergenceMessage() const;  // which body/joint and why
  double time() const;                           // s
  uint64_t stepCount() const;
  // Whether the last step was taken in joint coordinates (WorldOptions::stepper).
  bool jointSpaceActive() const;
  // Decides the stepper now (otherwise the first step after bodies or robots
  // change does). Throws std::invalid_argument with the reason when the
  // stepper is kJointSpace and the world cannot be stepped so.
  void prepare();
  // Counts since the world was built (or resetSolverStats).
  const SolverStats& solverStats() const;
  void resetSolverStats();
  // Why the world steps as it does, decided at the first step after bodies
  // or robots change: "" while undecided, else e.g. "every dynamic body is a
  // link of a fixed-base robot: joint space" or "body 'sponge' is free: the
  // whole world steps in ODE". stepperChanges() counts the decisions that
  // changed the stepper (the first decision included).
  const std::string& stepperReason() const;
  int stepperChanges() const;
  // FNV-1a over position, quaternion, linear and angular velocity of every
  // ODE body in creation order: equal scenes and inputs give equal hashes.
  uint64_t stateHash() const;

  // ---- contacts -----------------------------------------------------------
  GroupId groupId(const std::string& name) const;  // -1 when unknown
  const std::string& groupName(GroupId id) const;
  int groupCount() const;
  int numGroups() const;
  // Whether shapes of two groups collide at all (default: yes).
  void setGroupsCollide(const std::string& a, const std::string& b, bool collide);
  // Makes a group's surface compliant: its contacts act as a spring-damper
  // along the normal, F = stiffness * depth + damping * depth rate (ODE's
  // ERP = h k / (h k + c), CFM = 1 / (h k + c)), instead of the near-rigid
  // WorldOptions::contact. Models soft tissue or padding: a 9 cm cloth on a
  // rigid capsule gets one contact point that jumps between the cloth's ends
  // (200 N single-step peaks); on skin the force follows the indentation.
  // The stiffness is per pair of touching shapes, shared by the pair's contact
  // points. Two compliant groups in contact act in series. stiffness 0: rigid.
  // Throws std::invalid_argument for negative values or a stiffness of zero
  // with a non-zero damping.
  void setGroupCompliance(const std::string& group, double stiffness_N_m, double damping_N_s_m);
  const std::vector<Contact>& contacts() const;  // of the last step
  ContactTotal contactTotal(const std::string& group_a, const std::string& group_b) const;
  ContactTotal contactTotal(GroupId a, GroupId b) const;
  int droppedContacts() const;   // last step, beyond max_contacts
  int skippedShapes() const;     // mesh shapes without triangles, never simulated

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
