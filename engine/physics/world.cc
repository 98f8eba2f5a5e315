#include "engine/physics/world.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <ode/ode.h>
#include <ode/threading_impl.h>

#include "engine/model/kinematics.h"
#include "engine/physics/joint_space.h"
#include "engine/physics/joint_space_rows.h"
#include "engine/physics/mass_props.h"
#include "engine/physics/multibody.h"
#include "engine/physics/servoed_arm.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ODE's global state is set up once per process and never torn down:
// re-initialising after dCloseODE would invalidate the per-thread collision
// data other Worlds on other threads still hold.
void ensureOdeInitialised() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    // ODE prints LCP notes ("LCP internal error, s <= 0") on stderr; the
    // divergence check reports what matters, so keep the terminal quiet.
    dSetMessageHandler([](int, const char*, va_list) {});
  });
  // OPCODE trimesh collision needs per-thread data in every stepping thread.
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

void toOde(const Eigen::Matrix3d& r, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = r(i, j);
    out[i * 4 + 3] = 0.0;
  }
}

Eigen::Matrix3d fromOde(const dReal* r) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r[i * 4 + j];
  return m;
}

Eigen::Vector3d vec(const dReal* v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

double wrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

// Unit-density solid of a geometry, centred on its origin, in its axes.
MassProps unitDensityProps(const Geometry& g, const MeshData* mesh) {
  MassProps p;
  Eigen::Vector3d box = Eigen::Vector3d::Zero();
  switch (g.type) {
    case GeometryType::kSphere: {
      const double r = g.size.x();
      p.mass = 4.0 / 3.0 * kPi * r * r * r;
      p.inertia = Eigen::Matrix3d::Identity() * 0.4 * p.mass * r * r;
      return p;
    }
    case GeometryType::kCylinder: {
      const double r = g.size.x(), h = g.size.y();
      p.mass = kPi * r * r * h;
      const double ixx = p.mass * (3 * r * r + h * h) / 12.0;
      p.inertia = Eigen::Vector3d(ixx, ixx, 0.5 * p.mass * r * r).asDiagonal();
      return p;
    }
    case GeometryType::kCapsule: {
      const double r = g.size.x(), h = g.size.y();
      const double mc = kPi * r * r * h, ms = 4.0 / 3.0 * kPi * r * r * r;
      p.mass = mc + ms;
      const double ixx = mc * (h * h / 12.0 + r * r / 4.0) + ms * (0.4 * r * r + h * h / 4.0 + 3.0 * h * r / 8.0);
      const double izz = 0.5 * mc * r * r + 0.4 * ms * r * r;
      p.inertia = Eigen::Vector3d(ixx, ixx, izz).asDiagonal();
      return p;
    }
    case GeometryType::kMesh: {
      if (!mesh || mesh->positions.empty()) return p;
      Eigen::Vector3f lo = mesh->positions[0], hi = lo;
      for (const auto& v : mesh->positions) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      box = ((hi - lo).cast<double>()).cwiseProduct(g.mesh_scale.cwiseAbs());
      p.com = (0.5 * (hi + lo)).cast<double>().cwiseProduct(g.mesh_scale);
      break;
    }
    case GeometryType::kBox:
      box = g.size;
      break;
  }
  p.mass = box.x() * box.y() * box.z();
  p.inertia = Eigen::Vector3d(box.y() * box.y() + box.z() * box.z(), box.x() * box.x() + box.z() * box.z(),
                              box.x() * box.x() + box.y() * box.y())
                  .asDiagonal();
  p.inertia *= p.mass / 12.0;
  return p;
}

// Link poses in the world at q: model/kinematics' forward kinematics (the
// one FK of the code), then the base.
void forwardPass(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q,
                 std::vector<Eigen::Isometry3d>* out) {
  forwardKinematics(model, q, *out);
  for (Eigen::Isometry3d& p : *out) p = base * p;
}

void fnv(uint64_t* h, const dReal* v, int n) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(v);
  for (size_t i = 0; i < n * sizeof(dReal); ++i) {
    *h ^= p[i];
    *h *= 1099511628211ull;
  }
}

}  // namespace

struct World::Impl {
  struct GeomInfo {
    BodyId body;
    GroupId group;
    Eigen::Isometry3d local;  // geom in the body (user) frame, for static re-placement
  };
  struct Body {
    std::string name;
    GroupId group = -1;
    BodyType type = BodyType::kDynamic;
    dBodyID body = nullptr;  // null for static
    std::vector<dGeomID> geoms;
    Eigen::Isometry3d com_offset = Eigen::Isometry3d::Identity();  // ODE frame in user frame
    Eigen::Isometry3d static_pose = Eigen::Isometry3d::Identity();
    double mass = 0.0;
    double carried_mass = 0.0;  // this body plus everything distal (robots)
    int robot = -1;
  };
  struct Dof {
    dJointID joint = nullptr;
    bool hinge = true;
    bool continuous = false;
    double q0 = 0.0;
    double lower = 0.0, upper = 0.0;
    bool ode_stops = false;  // else soft limits in the servo (range wider than +-pi)
    double effort = 0.0;     // 0 = unlimited
    double raw_prev = 0.0;
    double damping = 0.0;        // URDF joint damping, N m s/rad, always applied
    double teach_damping = 0.0;  // replaces it in teach mode (never smaller)
    double limit_kp = 0.0, limit_kd = 0.0;
  };
  struct Robot {
    Multibody mb;  // its link groups, group masses and bodies on dofs (the one source of its inertias)
    RobotModel model;
    RobotOptions options;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    std::vector<BodyId> link_body;
    std::vector<Eigen::Isometry3d> link_offset;  // link in its body's user frame
    std::vector<BodyId> bodies;                  // in creation order
    std::vector<int> body_root_link;             // per entry of `bodies`
    std::vector<Dof> dofs;
    Eigen::VectorXd q, qd, q_target, qd_target, kp, kd, effort_out;
    bool teach = false;
    std::vector<Eigen::Isometry3d> fk_scratch, fk_next;
    // kinematic drive (RobotOptions::kinematic)
    int compliant_link = -1;     // its body is the dynamic one
    dJointID wrist = nullptr;    // the soft fixed joint to the parent body
    // RobotOptions::wrist_from_arm: the compliant body carried by a shadow of
    // the dynamic arm (its bodies, servo and gains; only the compliant body
    // collides), stepped in joint space (jsStep); the links stay at the targets
    struct ArmWrist {
      ServoedArm arm;                   // the dynamic arm's bodies and gains
      Eigen::VectorXd q, qd;            // the shadow's joints
      std::vector<Eigen::Isometry3d> fk;  // the shadow's link poses (jsPlace)
      int js_first = -1, js_tool = -1;  // its first js body; the one carrying the compliant body
    };
    std::unique_ptr<ArmWrist> arm_wrist;
    double elapsed = 0.0;        // s since the last setJointTargets
    int since_placed = 0;        // steps since the bodies were last placed
    Eigen::VectorXd q_scratch;
  };

  WorldOptions opt;
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  dSpaceID space = nullptr;  // the root: holds the three below (split_spaces) or every geom
  dSpaceID static_space = nullptr, kinematic_space = nullptr, dynamic_space = nullptr;
  std::vector<std::pair<dGeomID, dGeomID>> candidates;  // this step's pairs (split_spaces)
  dJointGroupID contact_group = nullptr;
  std::vector<Body> bodies;
  std::vector<GeomInfo> geom_info;
  std::vector<dTriMeshDataID> trimesh_data;
  std::vector<std::unique_ptr<std::vector<float>>> trimesh_vertices;
  std::vector<std::unique_ptr<std::vector<dTriIndex>>> trimesh_indices;
  std::vector<Robot> robots;
  std::vector<std::string> groups;
  std::vector<char> group_no_collide;  // groups.size()^2, grown on demand
  struct Compliance {
    double k = 0, c = 0;  // N/m, N s/m; k == 0: rigid
  };
  std::vector<Compliance> group_compliance;  // per group
  int group_capacity = 0;

  std::vector<Contact> contacts;
  std::vector<dJointFeedback> feedback;  // fixed size max_contacts, never reallocated
  std::vector<dContact> pair_buffer;
  int dropped = 0;
  int skipped_shapes = 0;

  bool perturb = false;
  BodyId perturb_body = -1;
  Eigen::Vector3d perturb_local = Eigen::Vector3d::Zero();
  Eigen::Vector3d perturb_target = Eigen::Vector3d::Zero();
  double perturb_stiffness = 0.0;

  bool diverged = false;
  std::string divergence;
  // True while every dynamic body's state is the one the last checkState()
  // passed: set by step()'s check after the solver, cleared by whatever sets
  // a pose or a velocity (setPose, setBodyVelocity). step() checks the state
  // before the solver only when it is false, so every state the solver sees
  // has been checked once (a step used to check it twice).
  bool state_checked = false;
  double time = 0.0;
  uint64_t steps = 0;

  // ---- joint-space stepping (WorldOptions::joint_space) ----------------------
  // One JointSpaceDynamics body per dynamic robot body (all robots in one
  // forest), decided again at the first step after bodies or robots change.
  bool js_dirty = true;
  bool js_active = false;
  bool js_fresh = false;  // js's configuration is the bodies' current one
  JointSpaceDynamics js;
  std::vector<BodyId> js_body;             // per js body: its World body
  std::vector<int> js_robot, js_dof;       // per js body: robot and the robot's dof it moves on
  std::vector<int> js_of_body;             // per World body: js index or -1
  std::vector<std::vector<int>> js_of_dof;  // per robot: dof -> js index
  Eigen::VectorXd js_qd;
  std::vector<Eigen::Vector3d> js_force, js_torque;
  // per contact of the step: the point as the joint-space rows take it (our
  // own struct, joint_space_rows.h: filled from ODE's collision, no dContact)
  std::vector<JointSpaceContact> js_contacts;
  SolverStats stats;
  std::string stepper_reason;
  int stepper_changes = 0;
  bool stepper_decided = false;
  bool js_refused = false;  // Stepper::kJointSpace asked for and impossible

  explicit Impl(const WorldOptions& o) : opt(o) {
    if (!(opt.timestep > 0.0)) throw std::invalid_argument("World: timestep must be > 0");
    const LcpOptions& lcp = opt.contact_solver;
    if (!(lcp.tolerance > 0.0) || !std::isfinite(lcp.tolerance) || lcp.max_sweeps < 1)
      throw std::invalid_argument("World: the contact solver's tolerance must be > 0 and its sweep cap >= 1");
    if (lcp.method == LcpMethod::kDantzig && !LcpDantzigAvailable())
      throw std::invalid_argument(
          "World: the Dantzig contact solver is not in this build (install libdart-external-odelcpsolver-dev and "
          "rebuild)");
    if (opt.max_constraint_rows < 1 || opt.max_constraint_rows > 8192)
      throw std::invalid_argument("World: max_constraint_rows must be within 1..8192");
    opt.max_contacts = std::max(1, opt.max_contacts);
    opt.max_contacts_per_pair = std::clamp(opt.max_contacts_per_pair, 1, 64);
    ensureOdeInitialised();
    world = dWorldCreate();
    dWorldSetGravity(world, opt.gravity.x(), opt.gravity.y(), opt.gravity.z());
    dWorldSetERP(world, opt.erp);
    dWorldSetCFM(world, opt.cfm);
    dWorldSetContactSurfaceLayer(world, opt.contact_surface_layer);
    dWorldSetQuickStepNumIterations(world, opt.quick_iterations);
    dWorldSetAutoDisableFlag(world, 0);
    // a stepping "thread pool" of its own (ODE's default one is shared by every
    // world, so two worlds stepped on two threads, as the DMP panel's preview
    // beside the scene's run, corrupt its job list)
    threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(world, dThreadingImplementationGetFunctions(threading), threading);
    // a simple space tests pairs in insertion order: deterministic and fast
    // enough for the tens of geoms of a workbench scene
    space = dSimpleSpaceCreate(nullptr);
    if (opt.split_spaces) {
      // (destroyed with the root: cleanup mode)
      static_space = dHashSpaceCreate(space);
      kinematic_space = dSimpleSpaceCreate(space);
      dynamic_space = dSimpleSpaceCreate(space);
      candidates.reserve(256);
    }
    contact_group = dJointGroupCreate(0);
    contacts.reserve(opt.max_contacts);
    feedback.resize(opt.max_contacts);
    js_contacts.resize(size_t(opt.max_contacts));
    pair_buffer.resize(opt.max_contacts_per_pair);
  }

  ~Impl() {
    dJointGroupDestroy(contact_group);
    dSpaceDestroy(space);  // destroys the geoms (cleanup mode on by default)
    for (dTriMeshDataID d : trimesh_data) dGeomTriMeshDataDestroy(d);
    dWorldDestroy(world);  // destroys bodies and remaining joints
    dThreadingFreeImplementation(threading);
  }

  GroupId internGroup(const std::string& name) {
    for (size_t i = 0; i < groups.size(); ++i)
      if (groups[i] == name) return static_cast<GroupId>(i);
    // the pair table is groups x groups: a few thousand at most (the scene
    // loader refuses more with a message)
    if (groups.size() >= size_t(kMaxContactGroups))
      throw std::length_error("World: more than " + std::to_string(kMaxContactGroups) + " contact groups");
    groups.push_back(name);
    group_compliance.emplace_back();
    const int n = static_cast<int>(groups.size());
    if (n > group_capacity) {
      const int cap = std::min(kMaxContactGroups, std::max(16, 2 * n));
      std::vector<char> grown(size_t(cap) * size_t(cap), 0);
      for (int a = 0; a < group_capacity; ++a)
        for (int b = 0; b < group_capacity; ++b)
          grown[size_t(a) * size_t(cap) + size_t(b)] = group_no_collide[size_t(a) * size_t(group_capacity) + size_t(b)];
      group_no_collide.swap(grown);
      group_capacity = cap;
    }
    return n - 1;
  }

  const Body& bodyAt(BodyId id) const {
    if (id < 0 || id >= static_cast<int>(bodies.size())) throw std::out_of_range("World: bad body id");
    return bodies[id];
  }
  Robot& robotAt(int r) {
    if (r < 0 || r >= static_cast<int>(robots.size())) throw std::out_of_range("World: bad robot index");
    return robots[r];
  }
  const Robot& robotAt(int r) const { return const_cast<Impl*>(this)->robotAt(r); }

  // Creates an ODE geom for a shape (in no space yet: attachGeom adds it), or
  // null when it cannot be.
  dGeomID createGeom(const Geometry& g, const MeshData* mesh) {
    switch (g.type) {
      case GeometryType::kBox:
        return dCreateBox(nullptr, g.size.x(), g.size.y(), g.size.z());
      case GeometryType::kSphere:
        return dCreateSphere(nullptr, g.size.x());
      case GeometryType::kCylinder:
        return dCreateCylinder(nullptr, g.size.x(), g.size.y());
      case GeometryType::kCapsule:
        return dCreateCapsule(nullptr, g.size.x(), g.size.y());
      case GeometryType::kMesh: {
        if (!mesh || mesh->indices.size() < 3 || mesh->positions.empty()) {
          ++skipped_shapes;
          return nullptr;
        }
        auto verts = std::make_unique<std::vector<float>>();
        verts->reserve(mesh->positions.size() * 3);
        for (const auto& p : mesh->positions)
          for (int k = 0; k < 3; ++k) verts->push_back(static_cast<float>(p[k] * g.mesh_scale[k]));
        auto idx = std::make_unique<std::vector<dTriIndex>>(mesh->indices.begin(), mesh->indices.end());
        // a negative scale mirrors the mesh: flip the winding to keep normals out
        if (g.mesh_scale.prod() < 0)
          for (size_t t = 0; t + 2 < idx->size(); t += 3) std::swap((*idx)[t + 1], (*idx)[t + 2]);
        dTriMeshDataID data = dGeomTriMeshDataCreate();
        dGeomTriMeshDataBuildSingle(data, verts->data(), 3 * sizeof(float),
                                    static_cast<int>(mesh->positions.size()), idx->data(),
                                    static_cast<int>(idx->size()), 3 * sizeof(dTriIndex));
        trimesh_data.push_back(data);
        trimesh_vertices.push_back(std::move(verts));
        trimesh_indices.push_back(std::move(idx));
        return dCreateTriMesh(nullptr, data, nullptr, nullptr, nullptr);
      }
    }
    return nullptr;
  }

  // Attaches a geom at `local` (in the body's user frame) to body `id`.
  // Category bits: bit 0 static or kinematic, bit 1 a dynamic body of no
  // robot, bit 2 + r the links of robot r (robots past 29 share bit 31).
  // ODE compares two geoms' boxes only when one's category meets the other's
  // collide bits; the pairs excluded here (fixed with fixed, two links of one
  // robot without self-collision) are ones nearCallback rejects anyway, so
  // this changes nothing but the time.
  static constexpr unsigned long kFixedBit = 1ul, kFreeBit = 2ul, kAllBits = 0xfffffffful;
  void setCollisionBits(dGeomID g, const Body& b) {
    if (!opt.collision_bits) return;
    if (b.type != BodyType::kDynamic) {
      dGeomSetCategoryBits(g, kFixedBit);
      dGeomSetCollideBits(g, kAllBits & ~kFixedBit);
    } else if (b.robot < 0) {
      dGeomSetCategoryBits(g, kFreeBit);
      dGeomSetCollideBits(g, kAllBits);
    } else {
      const unsigned long bit = 1ul << std::min(b.robot + 2, 31);
      dGeomSetCategoryBits(g, bit);
      const bool self = robots[size_t(b.robot)].options.self_collision || b.robot + 2 >= 31;
      dGeomSetCollideBits(g, self ? kAllBits : kAllBits & ~bit);
    }
  }

  dSpaceID spaceFor(BodyType type) const {
    if (!opt.split_spaces) return space;
    return type == BodyType::kStatic ? static_space : type == BodyType::kKinematic ? kinematic_space : dynamic_space;
  }

  void attachGeom(BodyId id, dGeomID g, GroupId group, const Eigen::Isometry3d& local) {
    Body& b = bodies[id];
    dSpaceAdd(spaceFor(b.type), g);
    setCollisionBits(g, b);
    geom_info.push_back(GeomInfo{id, group, local});
    dGeomSetData(g, reinterpret_cast<void*>(static_cast<intptr_t>(geom_info.size() - 1)));
    b.geoms.push_back(g);
    if (b.body) {
      dGeomSetBody(g, b.body);
      const Eigen::Isometry3d off = b.com_offset.inverse() * local;
      dMatrix3 r;
      toOde(off.linear(), r);
      dGeomSetOffsetPosition(g, off.translation().x(), off.translation().y(), off.translation().z());
      dGeomSetOffsetRotation(g, r);
    } else {
      placeStaticGeom(g, b.static_pose * local);
    }
  }

  static void placeStaticGeom(dGeomID g, const Eigen::Isometry3d& t) {
    dMatrix3 r;
    toOde(t.linear(), r);
    dGeomSetPosition(g, t.translation().x(), t.translation().y(), t.translation().z());
    dGeomSetRotation(g, r);
  }

  // New body record with an ODE body (unless static) at user pose `pose`.
  BodyId createBody(const std::string& name, GroupId group, BodyType type, const MassProps& mass,
                    const Eigen::Isometry3d& pose, int robot) {
    Body b;
    b.name = name;
    b.group = group;
    b.type = type;
    b.robot = robot;
    b.static_pose = pose;
    if (type != BodyType::kStatic) {
      b.body = dBodyCreate(world);
      b.com_offset = Eigen::Isometry3d::Identity();
      b.com_offset.translation() = mass.com;
      if (type == BodyType::kDynamic) {
        b.mass = mass.mass;
        dMass m;
        dMassSetZero(&m);
        // ODE wants the centre of mass at the body origin: the ODE body frame
        // is the user frame shifted to the com, axes unchanged.
        const Eigen::Matrix3d& i = mass.inertia;
        dMassSetParameters(&m, mass.mass, 0, 0, 0, i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2));
        dBodySetMass(b.body, &m);
      } else {
        dBodySetKinematic(b.body);
      }
      dBodySetData(b.body, reinterpret_cast<void*>(static_cast<intptr_t>(bodies.size())));
    }
    bodies.push_back(std::move(b));
    const BodyId id = static_cast<BodyId>(bodies.size()) - 1;
    setPose(id, pose);
    return id;
  }

  void setPose(BodyId id, const Eigen::Isometry3d& pose) {
    Body& b = bodies[id];
    state_checked = false;
    js_fresh = false;
    if (!b.body) {
      b.static_pose = pose;
      for (dGeomID g : b.geoms) {
        const GeomInfo& gi = geom_info[reinterpret_cast<intptr_t>(dGeomGetData(g))];
        placeStaticGeom(g, pose * gi.local);
      }
      return;
    }
    const Eigen::Isometry3d t = pose * b.com_offset;
    dMatrix3 r;
    toOde(t.linear(), r);
    dBodySetPosition(b.body, t.translation().x(), t.translation().y(), t.translation().z());
    dBodySetRotation(b.body, r);
    dBodySetLinearVel(b.body, 0, 0, 0);
    dBodySetAngularVel(b.body, 0, 0, 0);
  }

  Eigen::Isometry3d pose(BodyId id) const {
    const Body& b = bodies[id];
    if (!b.body) return b.static_pose;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = fromOde(dBodyGetRotation(b.body));
    t.translation() = vec(dBodyGetPosition(b.body));
    return t * b.com_offset.inverse();
  }

  // ---- robots ---------------------------------------------------------------

  int addRobot(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q0,
               const RobotOptions& options);
  void placeRobot(Robot& r, const Eigen::VectorXd& q);
  void readJoints(Robot& r, bool reset);
  bool driveKinematic(Robot& r, int robot_index);
  bool applyServo(Robot& r, int robot_index);

  // ---- stepping -------------------------------------------------------------

  static void nearCallbackThunk(void* data, dGeomID g1, dGeomID g2) {
    static_cast<Impl*>(data)->nearCallback(g1, g2);
  }
  // split_spaces: collects the candidate pairs (recursing into a space handed
  // over whole), lower creation index first
  static void collectThunk(void* data, dGeomID g1, dGeomID g2) {
    Impl* m = static_cast<Impl*>(data);
    if (dGeomIsSpace(g1) || dGeomIsSpace(g2)) {
      dSpaceCollide2(g1, g2, data, &Impl::collectThunk);
      return;
    }
    if (reinterpret_cast<intptr_t>(dGeomGetData(g1)) > reinterpret_cast<intptr_t>(dGeomGetData(g2))) std::swap(g1, g2);
    m->candidates.emplace_back(g1, g2);
  }
  void collide();
  void nearCallback(dGeomID g1, dGeomID g2);
  bool checkState();
  StepStatus step();
  void decideJointSpace();
  void jsPlace();
  bool jsStep();
  void integrateKinematic();
  bool rowCapExceeded() {
    std::ostringstream s;
    s << "the joint-space step needs more than " << js.rowCapacity() << " constraint rows at t=" << time << " s ("
      << contacts.size() << " contacts); raise WorldOptions::max_constraint_rows (now " << opt.max_constraint_rows
      << ") or lower max_contacts / max_contacts_per_pair";
    divergence = s.str();
    return false;
  }
  void armWristForces(Robot& r);
  void armWristServo(Robot& r);
};

int World::Impl::addRobot(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q0,
                          const RobotOptions& options) {
  const int n_links = static_cast<int>(model.links.size());
  if (n_links == 0) throw std::invalid_argument("World::addRobot: robot '" + model.name + "' has no links");
  if (q0.size() != model.numDofs())
    throw std::invalid_argument("World::addRobot: q0 has " + std::to_string(q0.size()) + " values, robot '" +
                                model.name + "' has " + std::to_string(model.numDofs()) + " dofs");
  if (!q0.allFinite())
    throw std::invalid_argument("World::addRobot: robot '" + model.name + "': q0 must be finite");
  for (const Eigen::VectorXd* g : {&options.kp, &options.kd})
    if (g->size() == model.numDofs() && (!g->allFinite() || (g->array() < 0.0).any()))
      throw std::invalid_argument("World::addRobot: robot '" + model.name + "': servo gains must be finite and >= 0");
  const int robot_index = static_cast<int>(robots.size());
  robots.emplace_back();
  Robot& r = robots.back();
  r.model = model;
  r.options = options;
  r.base = base;
  forwardPass(model, base, q0, &r.fk_scratch);
  const std::vector<Eigen::Isometry3d>& fk = r.fk_scratch;

  auto linkGroupName = [&](int link) {
    for (const auto& [name, group] : options.link_groups)
      if (name == model.links[link].name) return group;
    return options.group;
  };
  // group links rigidly joined by fixed joints; the group's first link is its root
  if (options.kinematic && !options.compliant_link.empty()) {
    r.compliant_link = model.linkIndex(options.compliant_link);
    if (r.compliant_link < 0 || model.links[size_t(r.compliant_link)].parent_joint < 0) {
      robots.pop_back();
      throw std::invalid_argument("World::addRobot: robot '" + model.name + "' has no child link named '" +
                                  options.compliant_link + "' for the compliant wrist");
    }
    if (!(options.wrist_stiffness > 0) || !std::isfinite(options.wrist_stiffness) || !(options.wrist_damping >= 0) ||
        !std::isfinite(options.wrist_damping) || !(options.wrist_gain_timestep > 0) ||
        !std::isfinite(options.wrist_gain_timestep)) {
      robots.pop_back();
      throw std::invalid_argument(
          "World::addRobot: the wrist stiffness and gain timestep must be positive and the damping >= 0");
    }
    // the whole tool: up through fixed joints while the parent shares the contact group
    while (options.compliant_whole_group) {
      const Joint& pj = model.joints[size_t(model.links[size_t(r.compliant_link)].parent_joint)];
      if (pj.type != JointType::kFixed || model.links[size_t(pj.parent_link)].parent_joint < 0 ||
          linkGroupName(pj.parent_link) != linkGroupName(r.compliant_link))
        break;
      r.compliant_link = pj.parent_link;
    }
  }
  // (the compliant link of a kinematic robot starts a group of its own)
  try {
    r.mb = Multibody::Build(model, base, options.min_body_mass, r.compliant_link);
  } catch (const std::invalid_argument&) {
    robots.pop_back();
    throw;
  }
  const std::vector<int>& group_root = r.mb.group_root;
  r.link_body.assign(n_links, -1);
  r.link_offset = r.mb.link_offset;
  for (int root = 0; root < n_links; ++root) {
    if (group_root[root] != root) continue;
    const MassProps& mass = r.mb.group_mass[size_t(root)];

    const bool is_base = model.links[root].parent_joint < 0;
    BodyType type = (is_base && options.fixed_base) ? BodyType::kKinematic : BodyType::kDynamic;
    if (options.kinematic) type = root == r.compliant_link ? BodyType::kDynamic : BodyType::kKinematic;
    const GroupId body_group = internGroup(linkGroupName(root));
    const BodyId id = createBody(model.name + "/" + model.links[root].name, body_group, type, mass, fk[root],
                                 robot_index);
    r.bodies.push_back(id);
    r.body_root_link.push_back(root);
    for (int l = 0; l < n_links; ++l) {
      if (group_root[l] != root) continue;
      r.link_body[l] = id;
      const Link& link = model.links[l];
      const std::vector<Geometry>& shapes =
          (link.collisions.empty() && options.use_visuals_without_collisions) ? link.visuals : link.collisions;
      const GroupId gid = internGroup(linkGroupName(l));
      for (const Geometry& g : shapes) {
        const MeshData* mesh = nullptr;
        if (g.type == GeometryType::kMesh && options.mesh_lookup) mesh = options.mesh_lookup(g.mesh_path);
        dGeomID geom = createGeom(g, mesh);
        if (geom) attachGeom(id, geom, gid, r.link_offset[l] * g.origin);
      }
    }
  }

  // carried mass (for the drag spring): body plus all distal bodies
  for (int l = n_links - 1; l >= 0; --l) {
    if (group_root[l] != l) continue;
    Body& b = bodies[r.link_body[l]];
    b.carried_mass += b.mass;
    const int pj = model.links[l].parent_joint;
    if (pj >= 0) bodies[r.link_body[model.joints[pj].parent_link]].carried_mass += b.carried_mass;
  }

  // joints, attached (child, parent) so ODE's angle is the child's rotation
  // relative to the parent about the axis, the URDF sign
  const int n_dofs = model.numDofs();
  r.dofs.resize(n_dofs);
  r.q = q0;
  r.qd = Eigen::VectorXd::Zero(n_dofs);
  r.q_target = q0;
  r.qd_target = Eigen::VectorXd::Zero(n_dofs);
  r.kp = Eigen::VectorXd::Zero(n_dofs);
  r.kd = Eigen::VectorXd::Zero(n_dofs);
  r.effort_out = Eigen::VectorXd::Zero(n_dofs);
  const double dt = opt.timestep;
  for (int d = 0; d < n_dofs; ++d) {
    const Joint& j = model.dofJoint(d);
    Dof& dof = r.dofs[d];
    const BodyId child = r.link_body[j.child_link], parent = r.link_body[j.parent_link];
    const Eigen::Vector3d axis_w = fk[j.child_link].linear() * j.axis.normalized();
    const Eigen::Vector3d anchor = fk[j.child_link].translation();
    dof.q0 = q0[d];
    dof.continuous = j.type == JointType::kContinuous;
    dof.hinge = j.type != JointType::kPrismatic;
    dof.lower = dof.continuous ? -INFINITY : j.lower;
    dof.upper = dof.continuous ? INFINITY : j.upper;
    dof.effort = j.effort;
    dof.damping = std::max(0.0, j.damping);
    if (options.kinematic) {
      // no ODE joint: the bodies follow the targets (driveKinematic)
    } else if (dof.hinge) {
      dof.joint = dJointCreateHinge(world, nullptr);
      dJointAttach(dof.joint, bodies[child].body, bodies[parent].body);
      dJointSetHingeAnchor(dof.joint, anchor.x(), anchor.y(), anchor.z());
      dJointSetHingeAxis(dof.joint, axis_w.x(), axis_w.y(), axis_w.z());
      // ODE measures angles in (-pi, pi] from the pose at creation (q0), so its
      // stops only work when the whole range fits in that window
      const double lo = dof.lower - dof.q0, hi = dof.upper - dof.q0;
      if (!dof.continuous && lo > -kPi + 0.05 && hi < kPi - 0.05 && lo <= hi) {
        dJointSetHingeParam(dof.joint, dParamLoStop, lo);
        dJointSetHingeParam(dof.joint, dParamHiStop, hi);
        dof.ode_stops = true;
      }
    } else {
      dof.joint = dJointCreateSlider(world, nullptr);
      dJointAttach(dof.joint, bodies[child].body, bodies[parent].body);
      dJointSetSliderAxis(dof.joint, axis_w.x(), axis_w.y(), axis_w.z());
      const double lo = dof.lower - dof.q0, hi = dof.upper - dof.q0;
      if (lo <= hi) {
        dJointSetSliderParam(dof.joint, dParamLoStop, lo);
        dJointSetSliderParam(dof.joint, dParamHiStop, hi);
        dof.ode_stops = true;
      }
    }

  }
  {
    // the default gains (multibody.h's one formula, from the model's inertias at q0)
    GainRule rule;
    rule.timestep = dt;
    rule.kp_per_effort = options.kp_per_effort;
    rule.default_kp = options.default_kp;
    rule.teach_settle_time = options.teach_settle_time;
    rule.kp = options.kp;
    rule.kd = options.kd;
    ServoGains g;
    try {
      g = DefaultServoGains(r.mb, q0, rule);
    } catch (const std::invalid_argument&) {
      robots.pop_back();
      throw;
    }
    r.kp = g.kp;
    r.kd = g.kd;
    for (int d = 0; d < n_dofs; ++d) {
      Dof& dof = r.dofs[size_t(d)];
      dof.teach_damping = std::max(dof.damping, g.teach_damping[d]);
      dof.limit_kp = g.limit_kp[d];
      dof.limit_kd = g.limit_kd[d];
    }
  }
  if (r.compliant_link >= 0) {
    // the wrist: a fixed joint whose rows are springs, k = ERP / (h CFM),
    // c = (1 - ERP) / CFM per row (N/m on the linear rows, N m/rad on the
    // angular ones)
    const Joint& pj = model.joints[size_t(model.links[size_t(r.compliant_link)].parent_joint)];
    const Body& child = bodies[size_t(r.link_body[size_t(r.compliant_link)])];
    const Body& parent = bodies[size_t(r.link_body[size_t(pj.parent_link)])];
    const double k = options.wrist_stiffness, c = options.wrist_damping;
    if (options.wrist_from_arm) {
      ServoedArm::Gains g;
      g.kp_per_effort = options.kp_per_effort;
      g.default_kp = options.default_kp;
      g.min_body_mass = options.min_body_mass;
      g.gain_timestep = options.wrist_gain_timestep;
      g.kp = options.kp;
      g.kd = options.kd;
      r.arm_wrist = std::make_unique<Robot::ArmWrist>();
      r.arm_wrist->q = q0;
      r.arm_wrist->qd = Eigen::VectorXd::Zero(q0.size());
      try {
        r.arm_wrist->arm = ServoedArm(model, base, q0, g);
      } catch (const std::invalid_argument&) {
        robots.pop_back();
        throw;
      }
    }
    // (with wrist_from_arm, the fallback when the world steps with ODE)
    r.wrist = dJointCreateFixed(world, nullptr);
    dJointAttach(r.wrist, child.body, parent.body);
    dJointSetFixed(r.wrist);
    dJointSetFixedParam(r.wrist, dParamERP, dt * k / (dt * k + c));
    dJointSetFixedParam(r.wrist, dParamCFM, 1.0 / (dt * k + c));
  }
  r.q_scratch = q0;
  r.fk_next = r.fk_scratch;
  readJoints(r, true);
  r.options.mesh_lookup = nullptr;  // only needed while building; may capture the caller's locals
  return robot_index;
}

void World::Impl::placeRobot(Robot& r, const Eigen::VectorXd& q) {
  // a body's frame is the frame of its first (root) link
  forwardPass(r.model, r.base, q, &r.fk_scratch);
  for (size_t i = 0; i < r.bodies.size(); ++i) setPose(r.bodies[i], r.fk_scratch[r.body_root_link[i]]);
}

// Reads joint values from ODE; `reset` re-anchors the unwrapping at r.q.
void World::Impl::readJoints(Robot& r, bool reset) {
  if (r.options.kinematic) {
    r.q = r.q_target + r.elapsed * r.qd_target;
    r.qd = r.qd_target;
    return;
  }
  if (js_active) {
    // the joint-space state is q, qd itself; a reset (the bodies were placed,
    // at rest) zeroes qd (decideJointSpace re-anchors ODE's angles on a switch back)
    if (!reset) return;
    r.qd.setZero();
    js_fresh = false;
    return;
  }
  for (size_t d = 0; d < r.dofs.size(); ++d) {
    Dof& dof = r.dofs[d];
    if (dof.hinge) {
      const double raw = dJointGetHingeAngle(dof.joint);
      if (!reset) r.q[d] += wrapAngle(raw - dof.raw_prev);
      dof.raw_prev = raw;
      r.qd[d] = dJointGetHingeAngleRate(dof.joint);
    } else {
      if (!reset) r.q[d] = dof.q0 + dJointGetSliderPosition(dof.joint);
      r.qd[d] = dJointGetSliderPositionRate(dof.joint);
    }
  }
}

// Places a kinematic robot's bodies at FK(q(t)), q(t) = q_target + qd_target
// elapsed, moving at the velocity that reaches FK(q(t + h)) in one step (ODE
// integrates kinematic bodies), on the step after new targets and then every
// kKinematicPlaceEvery steps; in between ODE moves them on at those
// velocities (a straight line instead of FK's arc: 10 ms at 1 rad/s and 1 m
// is 50 um off). The compliant body is left to the wrist. False (and the
// divergence message) on a non-finite q.
constexpr int kKinematicPlaceEvery = 10;

bool World::Impl::driveKinematic(Robot& r, int robot_index) {
  if (r.since_placed > 0 && r.since_placed < kKinematicPlaceEvery) {
    ++r.since_placed;
    return true;
  }
  r.since_placed = 1;
  const double h = opt.timestep;
  r.q_scratch = r.q_target + r.elapsed * r.qd_target;
  if (!r.q_scratch.allFinite() || !r.qd_target.allFinite()) {
    std::ostringstream s;
    s << "robot '" << r.model.name << "' (" << robot_index << "): non-finite joint target at t=" << time
      << " s; check the joint targets";
    divergence = s.str();
    return false;
  }
  forwardPass(r.model, r.base, r.q_scratch, &r.fk_scratch);
  r.q_scratch += h * r.qd_target;
  forwardPass(r.model, r.base, r.q_scratch, &r.fk_next);
  for (size_t i = 0; i < r.bodies.size(); ++i) {
    const int link = r.body_root_link[i];
    if (link == r.compliant_link) continue;
    const BodyId id = r.bodies[i];
    setPose(id, r.fk_scratch[size_t(link)]);
    const Body& b = bodies[size_t(id)];
    if (!b.body) continue;
    const Eigen::Isometry3d now = r.fk_scratch[size_t(link)] * b.com_offset;
    const Eigen::Isometry3d next = r.fk_next[size_t(link)] * b.com_offset;
    const Eigen::Vector3d v = (next.translation() - now.translation()) / h;
    const Eigen::AngleAxisd turn(next.linear() * now.linear().transpose());
    const Eigen::Vector3d w = turn.axis() * (turn.angle() / h);
    dBodySetLinearVel(b.body, v.x(), v.y(), v.z());
    dBodySetAngularVel(b.body, w.x(), w.y(), w.z());
  }
  return true;
}

// Adds servo, teach damping, soft limits and gravity compensation for one
// robot. False (and the divergence message) on a non-finite effort.
bool World::Impl::applyServo(Robot& r, int robot_index) {
  for (size_t d = 0; d < r.dofs.size() && !r.options.kinematic; ++d) {
    const Dof& dof = r.dofs[d];
    double tau;
    if (r.teach) {
      tau = -dof.teach_damping * r.qd[d];
    } else {
      tau = r.kp[d] * (r.q_target[d] - r.q[d]) + r.kd[d] * (r.qd_target[d] - r.qd[d]);
      if (dof.effort > 0.0) tau = std::clamp(tau, -dof.effort, dof.effort);
    }
    r.effort_out[d] = tau;
    if (!r.teach) tau -= dof.damping * r.qd[d];  // the mechanism's own friction, outside the motor limit
    if (!dof.ode_stops && !js_active) {  // (joint space: hard stops for every range, jsStep)
      if (r.q[d] < dof.lower) tau += dof.limit_kp * (dof.lower - r.q[d]) - dof.limit_kd * std::min(r.qd[d], 0.0);
      if (r.q[d] > dof.upper) tau += dof.limit_kp * (dof.upper - r.q[d]) - dof.limit_kd * std::max(r.qd[d], 0.0);
    }
    if (!std::isfinite(tau)) {
      std::ostringstream s;
      s << "robot '" << r.model.name << "' (" << robot_index << ") joint '" << r.model.dofJoint(d).name
        << "': non-finite servo effort at t=" << time << " s (target " << r.q_target[d] << ", q " << r.q[d]
        << "); check the joint targets and gains";
      divergence = s.str();
      return false;
    }
    if (dof.hinge)
      dJointAddHingeTorque(dof.joint, tau);
    else
      dJointAddSliderForce(dof.joint, tau);
  }
  if (r.options.gravity_compensation) {
    for (BodyId id : r.bodies) {
      const Body& b = bodies[id];
      if (b.type != BodyType::kDynamic) continue;
      const Eigen::Vector3d f = -b.mass * opt.gravity;  // at the com = ODE body origin
      dBodyAddForce(b.body, f.x(), f.y(), f.z());
    }
  }
  return true;
}

void World::Impl::nearCallback(dGeomID g1, dGeomID g2) {
  const GeomInfo* ia = &geom_info[reinterpret_cast<intptr_t>(dGeomGetData(g1))];
  const GeomInfo* ib = &geom_info[reinterpret_cast<intptr_t>(dGeomGetData(g2))];
  if (ia->body == ib->body) return;
  const Body* a = &bodies[ia->body];
  const Body* b = &bodies[ib->body];
  const bool dyn_a = a->type == BodyType::kDynamic, dyn_b = b->type == BodyType::kDynamic;
  if (!dyn_a && !dyn_b) return;
  if (group_no_collide[ia->group * group_capacity + ib->group]) return;
  if (a->robot >= 0 && a->robot == b->robot) {
    if (!robots[a->robot].options.self_collision) return;
    if (a->body && b->body && dAreConnectedExcluding(a->body, b->body, dJointTypeContact)) return;
  }
  if (!dyn_a) {  // keep a dynamic so its feedback f1 is the force on a
    std::swap(g1, g2);
    std::swap(ia, ib);
    std::swap(a, b);
  }
  const int n = dCollide(g1, g2, opt.max_contacts_per_pair, &pair_buffer[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(contacts.size()) >= opt.max_contacts) {
      ++dropped;
      continue;
    }
    dContact& c = pair_buffer[i];
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    c.surface.mu = opt.contact.mu;
    c.surface.soft_erp = opt.contact.soft_erp;
    c.surface.soft_cfm = opt.contact.soft_cfm;
    const Compliance& ca = group_compliance[size_t(ia->group)];
    const Compliance& cb = group_compliance[size_t(ib->group)];
    if (ca.k > 0 || cb.k > 0) {
      // springs (and dampers) in series; a rigid side adds nothing
      const double k = ca.k > 0 && cb.k > 0 ? ca.k * cb.k / (ca.k + cb.k) : std::max(ca.k, cb.k);
      double d = ca.k > 0 ? ca.c : cb.c;
      if (ca.k > 0 && cb.k > 0) d = ca.c > 0 && cb.c > 0 ? ca.c * cb.c / (ca.c + cb.c) : 0.0;
      // the pair's n contact points share the spring: each carries k/n, c/n
      // (ERP unchanged, CFM times n), so the pair is k whatever n ODE reports
      const double h = opt.timestep;
      c.surface.soft_erp = h * k / (h * k + d);
      c.surface.soft_cfm = double(n) / (h * k + d);
    }
    if (opt.contact.bounce > 0.0) {
      c.surface.mode |= dContactBounce;
      c.surface.bounce = opt.contact.bounce;
      c.surface.bounce_vel = 0.01;
    }
    if (js_active) {
      // solved in joint space (jsStep)
      JointSpaceContact& jc = js_contacts[contacts.size()];
      jc.body_a = js_of_body[size_t(ia->body)];
      jc.body_b = js_of_body[size_t(ib->body)];
      jc.position = vec(c.geom.pos);
      jc.normal = vec(c.geom.normal);
      jc.depth = c.geom.depth;
      jc.velocity_b.setZero();  // a kinematic b's velocity at the point
      if (jc.body_b < 0 && b->body) {
        dVector3 pv;
        dBodyGetPointVel(b->body, c.geom.pos[0], c.geom.pos[1], c.geom.pos[2], pv);
        jc.velocity_b = vec(pv);
      }
      jc.soft_erp = c.surface.soft_erp;
      jc.soft_cfm = c.surface.soft_cfm;
      jc.mu = c.surface.mu;
      jc.bounce = (c.surface.mode & dContactBounce) ? c.surface.bounce : 0.0;
      jc.bounce_vel = c.surface.bounce_vel;
      // the point's name across steps: its geom pair (by creation) and its
      // place in the pair's points (the low 2 bits: its three rows)
      const uint64_t i1 = uint64_t(reinterpret_cast<intptr_t>(dGeomGetData(g1))) & 0xffffffu;
      const uint64_t i2 = uint64_t(reinterpret_cast<intptr_t>(dGeomGetData(g2))) & 0xffffffu;
      jc.key = (2ull << 56) | (i1 << 32) | (i2 << 8) | (uint64_t(std::min(i, 63)) << 2);
    } else {
      dJointID j = dJointCreateContact(world, contact_group, &c);
      dJointAttach(j, a->body, b->body);
      dJointFeedback* fb = &feedback[contacts.size()];
      std::memset(fb, 0, sizeof(*fb));
      dJointSetFeedback(j, fb);
    }
    Contact rec;
    rec.body_a = ia->body;
    rec.body_b = ib->body;
    rec.group_a = ia->group;
    rec.group_b = ib->group;
    rec.position = vec(c.geom.pos);
    rec.normal = vec(c.geom.normal);
    rec.depth = c.geom.depth;
    contacts.push_back(rec);
  }
}

// False (with the message) when any body state is non-finite or too fast.
bool World::Impl::checkState() {
  for (const Body& b : bodies) {
    if (!b.body || b.type != BodyType::kDynamic) continue;
    const dReal* p = dBodyGetPosition(b.body);
    const dReal* q = dBodyGetQuaternion(b.body);
    const dReal* v = dBodyGetLinearVel(b.body);
    const dReal* w = dBodyGetAngularVel(b.body);
    bool finite = true;
    for (int k = 0; k < 3; ++k) finite &= std::isfinite(p[k]) && std::isfinite(v[k]) && std::isfinite(w[k]);
    for (int k = 0; k < 4; ++k) finite &= std::isfinite(q[k]);
    const bool too_fast_v = finite && vec(v).norm() > opt.max_linear_speed;
    const bool too_fast_w = finite && vec(w).norm() > opt.max_angular_speed;
    if (finite && !too_fast_v && !too_fast_w) continue;
    std::ostringstream s;  // only on the way out: the hot path does not allocate
    if (!finite) {
      s << "body '" << b.name << "': non-finite position or velocity at t=" << time << " s";
    } else if (too_fast_v) {
      s << "body '" << b.name << "': linear speed " << vec(v).norm() << " m/s exceeds the limit "
        << opt.max_linear_speed << " m/s at t=" << time << " s";
    } else {
      s << "body '" << b.name << "': angular speed " << vec(w).norm() << " rad/s exceeds the limit "
        << opt.max_angular_speed << " rad/s at t=" << time << " s";
    }
    divergence = s.str();
    return false;
  }
  return true;
}

// Every candidate pair to nearCallback: one simple space's pairs in ODE's
// order, or (split_spaces) dynamic-dynamic, dynamic-static and
// dynamic-kinematic pairs sorted by the geoms' creation indices.
void World::Impl::collide() {
  if (!opt.split_spaces) {
    dSpaceCollide(space, this, &Impl::nearCallbackThunk);
    return;
  }
  candidates.clear();
  dSpaceCollide(dynamic_space, this, &Impl::collectThunk);
  dSpaceCollide2(reinterpret_cast<dGeomID>(dynamic_space), reinterpret_cast<dGeomID>(static_space), this,
                 &Impl::collectThunk);
  dSpaceCollide2(reinterpret_cast<dGeomID>(dynamic_space), reinterpret_cast<dGeomID>(kinematic_space), this,
                 &Impl::collectThunk);
  const auto index = [](dGeomID g) { return reinterpret_cast<intptr_t>(dGeomGetData(g)); };
  std::sort(candidates.begin(), candidates.end(), [&](const auto& a, const auto& b) {
    const intptr_t a1 = index(a.first), b1 = index(b.first);
    return a1 != b1 ? a1 < b1 : index(a.second) < index(b.second);
  });
  for (const auto& [g1, g2] : candidates) nearCallback(g1, g2);
}

StepStatus World::Impl::step() {
  if (diverged) return StepStatus::kDiverged;
  ensureOdeInitialised();
  if (js_dirty) decideJointSpace();
  if (js_refused) {
    divergence = stepper_reason;
    diverged = true;
    return StepStatus::kDiverged;
  }
  if (!state_checked && !checkState()) {
    diverged = true;
    return StepStatus::kDiverged;
  }
  for (size_t i = 0; i < robots.size(); ++i) {
    if ((robots[i].options.kinematic && !driveKinematic(robots[i], static_cast<int>(i))) ||
        !applyServo(robots[i], static_cast<int>(i))) {
      diverged = true;
      return StepStatus::kDiverged;
    }
  }
  if (perturb) {
    const Body& b = bodies[perturb_body];
    if (b.type == BodyType::kDynamic) {
      const Eigen::Vector3d p = pose(perturb_body) * perturb_local;
      dVector3 v;
      dBodyGetPointVel(b.body, p.x(), p.y(), p.z(), v);
      const double m_eff = b.robot >= 0 ? b.carried_mass : b.mass;
      const Eigen::Vector3d f =
          m_eff * (perturb_stiffness * (perturb_target - p) - 2.0 * std::sqrt(perturb_stiffness) * vec(v));
      if (!f.allFinite()) {
        divergence = "drag spring on body '" + b.name + "': non-finite force (check the target)";
        diverged = true;
        return StepStatus::kDiverged;
      }
      dBodyAddForceAtPos(b.body, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
    }
  }

  dJointGroupEmpty(contact_group);
  contacts.clear();
  dropped = 0;
  collide();
  if (js_active) {
    if (!jsStep()) {
      diverged = true;
      return StepStatus::kDiverged;
    }
  } else {
    if (opt.ode_step == OdeStep::kQuick)
      dWorldQuickStep(world, opt.timestep);
    else
      dWorldStep(world, opt.timestep);
    ++stats.ode_steps;
    for (size_t i = 0; i < contacts.size(); ++i) {
      Contact& c = contacts[i];
      c.force = vec(feedback[i].f1);
      c.normal_force = c.force.dot(c.normal);
    }
  }
  for (Robot& r : robots) {
    if (r.options.kinematic) r.elapsed += opt.timestep;
    readJoints(r, false);
  }
  time = static_cast<double>(++steps) * opt.timestep;
  if (!checkState()) {
    diverged = true;
    return StepStatus::kDiverged;
  }
  state_checked = true;
  return StepStatus::kOk;
}

// ---- joint-space stepping ---------------------------------------------------

namespace {

}  // namespace

// Whether the world steps in joint space: every dynamic body a link of a
// fixed-base, non-kinematic robot (and at least one), the direct stepper.
// Builds the forest when it does; when a world leaves joint space (a free
// body added after some steps), ODE's joint angles are re-anchored at q.
void World::Impl::decideJointSpace() {
  js_dirty = false;
  bool ok = opt.stepper != Stepper::kOde && opt.ode_step == OdeStep::kDirect, any = false;
  std::string reason;  // (allocates: only when the scene changed)
  if (opt.stepper == Stepper::kOde)
    reason = "the stepper 'ode' is chosen: the whole world steps in ODE";
  else if (opt.ode_step != OdeStep::kDirect)
    reason = "ODE's quick step is chosen: the whole world steps in ODE";
  for (size_t i = 0; i < bodies.size(); ++i) {
    const Body& b = bodies[i];
    if (b.type != BodyType::kDynamic) continue;
    const Robot* r = b.robot >= 0 ? &robots[size_t(b.robot)] : nullptr;
    const bool arm_wrist = r && r->arm_wrist && r->link_body[size_t(r->compliant_link)] == BodyId(i);
    if (!r || !r->options.fixed_base || (r->options.kinematic && !arm_wrist)) {
      if (ok) {
        if (!r)
          reason = "body '" + b.name + "' is free: the whole world steps in ODE";
        else if (!r->options.fixed_base)
          reason = "robot '" + r->model.name + "' has a floating base: the whole world steps in ODE";
        else
          reason = "robot '" + r->model.name + "' carries '" + b.name +
                   "' on a spring-damper wrist: the whole world steps in ODE";
      }
      ok = false;
    } else {
      any = true;
    }
  }
  if (ok && !any) reason = "no robot link is dynamic: the world steps in ODE";
  if (ok && any) reason = "every dynamic body is a link of a fixed-base robot: the robots step in joint space";
  js_refused = opt.stepper == Stepper::kJointSpace && !(ok && any);
  if (js_refused) {
    const size_t colon = reason.find(':');
    reason = "the stepper 'joint_space' cannot be honoured: " + reason.substr(0, colon) +
             (ok ? "" : " (it needs ODE's maximal coordinates)");
  }
  const bool was = js_active;
  js_active = ok && any;
  js_fresh = false;
  if (!stepper_decided || was != js_active) ++stepper_changes;
  stepper_decided = true;
  stepper_reason = std::move(reason);
  if (!js_active) {
    if (was)
      for (Robot& r : robots) readJoints(r, true);
    return;
  }
  std::vector<JointSpaceDynamics::Body> forest;
  js_body.clear();
  js_robot.clear();
  js_dof.clear();
  js_of_body.assign(bodies.size(), -1);
  js_of_dof.assign(robots.size(), {});
  for (size_t ri = 0; ri < robots.size(); ++ri) {
    Robot& r = robots[ri];
    js_of_dof[ri].assign(r.dofs.size(), -1);
    if (r.arm_wrist) {
      // the shadow arm's bodies; the compliant body rides on the one holding
      // its link, the others have no World body
      Robot::ArmWrist& aw = *r.arm_wrist;
      const JointSpaceDynamics& f = aw.arm.forest();
      aw.js_first = int(forest.size());
      aw.js_tool = aw.js_first + aw.arm.bodyOfLink(r.compliant_link);
      for (int k = 0; k < f.size(); ++k) {
        JointSpaceDynamics::Body jb = f.body(k);
        if (jb.parent >= 0) jb.parent += aw.js_first;
        const bool tool = aw.js_first + k == aw.js_tool;
        js_body.push_back(tool ? r.link_body[size_t(r.compliant_link)] : BodyId(-1));
        js_robot.push_back(int(ri));
        js_dof.push_back(-1);
        forest.push_back(jb);
      }
      js_of_body[size_t(r.link_body[size_t(r.compliant_link)])] = aw.js_tool;
      continue;
    }
    for (size_t i = 0; i < r.bodies.size(); ++i) {
      const BodyId id = r.bodies[i];
      const Body& b = bodies[size_t(id)];
      if (b.type != BodyType::kDynamic) continue;
      // a dynamic robot body starts at a movable joint (fixed joints merge)
      const Joint& j = r.model.joints[size_t(r.model.links[size_t(r.body_root_link[i])].parent_joint)];
      // (the masses ODE's bodies were given: the multibody's group masses)
      const MassProps& mass = r.mb.group_mass[size_t(r.body_root_link[i])];
      JointSpaceDynamics::Body jb;
      jb.parent = js_of_body[size_t(r.link_body[size_t(j.parent_link)])];
      jb.revolute = r.dofs[size_t(j.dof)].hinge;
      jb.mass = mass.mass;
      jb.inertia = mass.inertia;
      js_of_body[size_t(id)] = int(forest.size());
      js_of_dof[ri][size_t(j.dof)] = int(forest.size());
      js_body.push_back(id);
      js_robot.push_back(int(ri));
      js_dof.push_back(j.dof);
      forest.push_back(jb);
    }
  }
  js = JointSpaceDynamics(std::move(forest));
  // the rows a step can hold, reserved now (3 a contact, 1 a dof: its stop
  // and teach friction), within the cap
  int dofs = 0;
  for (const Robot& r : robots) dofs += int(r.dofs.size());
  js.reserveRows(int(std::min<int64_t>(opt.max_constraint_rows, 3 * int64_t(opt.max_contacts) + dofs)));
  js.setLcpOptions(opt.contact_solver);
  js_qd = Eigen::VectorXd::Zero(js.size());
  js_force.assign(size_t(js.size()), Eigen::Vector3d::Zero());
  js_torque.assign(size_t(js.size()), Eigen::Vector3d::Zero());
}

// js's configuration from the robots' q: com, axes, joint axes and anchors.
void World::Impl::jsPlace() {
  for (size_t ri = 0; ri < robots.size(); ++ri) {
    Robot& r = robots[ri];
    if (r.arm_wrist) {
      Robot::ArmWrist& aw = *r.arm_wrist;
      forwardPass(r.model, r.base, aw.q, &aw.fk);
      for (int k = 0; k < aw.arm.forest().size(); ++k) {
        const size_t jk = size_t(aw.js_first + k);
        const Eigen::Isometry3d& t = aw.fk[size_t(aw.arm.bodyLink(k))];
        const Joint& j = r.model.joints[size_t(r.model.links[size_t(aw.arm.bodyLink(k))].parent_joint)];
        js.rot[jk] = t.linear();
        js.com[jk] = t * aw.arm.bodyCom(k);
        js.axis[jk] = t.linear() * j.axis.normalized();
        js.anchor[jk] = t.translation();
      }
      continue;
    }
    if (r.options.kinematic) continue;
    forwardPass(r.model, r.base, r.q, &r.fk_scratch);
    for (size_t d = 0; d < r.dofs.size(); ++d) {
      const int k = js_of_dof[ri][d];
      if (k < 0) continue;
      const Joint& j = r.model.dofJoint(int(d));
      const Eigen::Isometry3d& child = r.fk_scratch[size_t(j.child_link)];
      const Body& b = bodies[size_t(js_body[size_t(k)])];
      js.rot[size_t(k)] = child.linear();  // the body's frame is its root link's, the joint's child
      js.com[size_t(k)] = child * b.com_offset.translation();
      js.axis[size_t(k)] = child.linear() * j.axis.normalized();
      js.anchor[size_t(k)] = child.translation();
    }
  }
  js_fresh = true;
}

// Kinematic bodies move on at their velocities, as dWorldStep moves them
// (position += h v, ODE's quaternion update).
void World::Impl::integrateKinematic() {
  const double h = opt.timestep;
  for (const Body& b : bodies) {
    if (b.type != BodyType::kKinematic || !b.body) continue;
    const Eigen::Vector3d v = vec(dBodyGetLinearVel(b.body)), w = vec(dBodyGetAngularVel(b.body));
    if (v.isZero(0.0) && w.isZero(0.0)) continue;
    const Eigen::Vector3d p = vec(dBodyGetPosition(b.body)) + h * v;
    dBodySetPosition(b.body, p.x(), p.y(), p.z());
    if (w.isZero(0.0)) continue;
    const dReal* q = dBodyGetQuaternion(b.body);
    const Eigen::Quaterniond qq(q[0], q[1], q[2], q[3]);
    const Eigen::Quaterniond dq = Eigen::Quaterniond(0, w.x(), w.y(), w.z()) * qq;
    Eigen::Vector4d next = qq.coeffs() + 0.5 * h * dq.coeffs();  // (x, y, z, w)
    next.normalize();
    const dQuaternion out = {next[3], next[0], next[1], next[2]};
    dBodySetQuaternion(b.body, out);
  }
}

// The shadow arm's applied forces (RobotOptions::wrist_from_arm): gravity
// compensated on every body (as applyServo does for a dynamic arm's), and
// what ODE's accumulators hold for the compliant body beyond its own
// compensation (addForce, the drag spring), moved to the com of the shadow
// body that carries it.
void World::Impl::armWristForces(Robot& r) {
  Robot::ArmWrist& aw = *r.arm_wrist;
  const bool comp = r.options.gravity_compensation;
  for (int k = 0; k < aw.arm.forest().size(); ++k) {
    const size_t jk = size_t(aw.js_first + k);
    const Eigen::Vector3d f_tool = js_force[jk];  // (the accumulators, read for js_tool only)
    const Eigen::Vector3d t_tool = js_torque[jk];
    js_force[jk] = comp ? Eigen::Vector3d(-aw.arm.forest().body(k).mass * opt.gravity) : Eigen::Vector3d::Zero();
    js_torque[jk].setZero();
    if (int(jk) != aw.js_tool) continue;
    const Body& b = bodies[size_t(r.link_body[size_t(r.compliant_link)])];
    const Eigen::Vector3d f = f_tool + (comp ? Eigen::Vector3d(b.mass * opt.gravity) : Eigen::Vector3d::Zero());
    const Eigen::Vector3d c = (aw.fk[size_t(r.compliant_link)] * b.com_offset).translation();
    js_force[jk] += f;
    js_torque[jk] = t_tool + (c - js.com[jk]).cross(f);
  }
}

// The shadow arm's servo, as applyServo drives the dynamic arm: kp (q_t -
// q) + kd (qd_t - qd) within the effort, less the URDF damping. Implicit by
// default (RobotOptions::wrist_implicit_servo): the spring at q + h qd+ and
// the dampers at qd+, so M gains h^2 kp + h (kd + damping) on the diagonal
// and the preview's 2.5 ms step stays stable with the gains capped for the
// full physics' 1 ms; a joint whose servo would saturate gets its capped
// effort, explicit.
void World::Impl::armWristServo(Robot& r) {
  Robot::ArmWrist& aw = *r.arm_wrist;
  const ServoedArm& a = aw.arm;
  const double h = opt.timestep;
  const bool implicit = r.options.wrist_implicit_servo;
  for (int k = 0; k < a.forest().size(); ++k) {
    const int d = a.bodyDof(k), jk = aw.js_first + k;
    const double effort = r.model.dofJoint(d).effort;
    const double spring = implicit ? r.q_target[d] - aw.q[d] - h * aw.qd[d] : r.q_target[d] - aw.q[d];
    const double tau = a.kp()[d] * spring + a.kd()[d] * (r.qd_target[d] - aw.qd[d]);
    js.f[jk] -= a.damping()[d] * aw.qd[d];
    if (effort > 0.0 && std::abs(tau) > effort) {
      js.f[jk] += std::clamp(tau, -effort, effort);
      continue;
    }
    js.f[jk] += tau;
    if (implicit) js.M(jk, jk) += h * h * a.kp()[d] + h * (a.kd()[d] + a.damping()[d]);
  }
}

// One step of the joint-space robots (replaces dWorldStep): the forces ODE's
// accumulators hold (servo torques, gravity compensation, drag spring,
// addForce), gravity, the LCP of this step's contacts, joint stops and teach
// friction, then q, qd and the ODE bodies' poses and velocities.
bool World::Impl::jsStep() {
  const double h = opt.timestep;
  // the last step left js placed and moving at (q, qd); anything that set a
  // pose or a velocity since cleared js_fresh
  if (!js_fresh) {
    jsPlace();
    for (size_t ri = 0; ri < robots.size(); ++ri) {
      for (size_t d = 0; d < js_of_dof[ri].size(); ++d)
        if (js_of_dof[ri][d] >= 0) js_qd[js_of_dof[ri][d]] = robots[ri].qd[Eigen::Index(d)];
      if (const Robot::ArmWrist* aw = robots[ri].arm_wrist.get())
        for (int k = 0; k < aw->arm.forest().size(); ++k) js_qd[aw->js_first + k] = aw->qd[aw->arm.bodyDof(k)];
    }
    js.velocities(js_qd);
  }
  for (size_t k = 0; k < js_body.size(); ++k) {
    if (js_body[k] < 0) continue;  // an arm wrist's virtual dof
    dBodyID body = bodies[size_t(js_body[k])].body;
    js_force[k] = vec(dBodyGetForce(body));
    js_torque[k] = vec(dBodyGetTorque(body));
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
  }
  for (Robot& r : robots)
    if (r.arm_wrist) armWristForces(r);
  js.dynamics(opt.gravity, js_force, js_torque);
  for (Robot& r : robots)
    if (r.arm_wrist) armWristServo(r);

  js.clearRows();
  // joint stops for every finite range, however wide (q is unwrapped here;
  // ODE's own stops only work within its +-pi window), with teach mode's
  // Coulomb friction in the same row (joint_space_rows.h)
  for (size_t ri = 0; ri < robots.size(); ++ri) {
    const Robot& r = robots[ri];
    const double fmax = r.teach ? r.options.teach_friction : 0.0;
    for (size_t d = 0; d < js_of_dof[ri].size(); ++d) {
      const int k = js_of_dof[ri][d];
      if (k < 0) continue;
      const Dof& dof = r.dofs[d];
      const JointSpaceLimit limit{k, r.q[Eigen::Index(d)], dof.lower, dof.upper, fmax, (1ull << 56) | (uint64_t(k) << 8)};
      if (!AddLimitRow(js, limit, h, opt.erp, opt.cfm)) return rowCapExceeded();
    }
  }
  // contacts: ODE's contact joint rows
  for (size_t i = 0; i < contacts.size(); ++i)
    if (!AddContactRows(js, js_contacts[i], h, opt.contact_surface_layer, opt.cfm)) return rowCapExceeded();
  if (!js.solve(h, &js_qd)) {
    std::ostringstream s;
    s << "joint-space mass matrix not positive definite at t=" << time << " s; check the robots' link inertias";
    divergence = s.str();
    return false;
  }
  ++stats.joint_space_steps;
  if (js.rows() > 0) {
    const LcpResult& res = js.lastLcp();
    ++stats.solves;
    stats.unconverged += res.converged ? 0 : 1;
    stats.fallbacks += res.fell_back ? 1 : 0;
    stats.sweeps += uint64_t(res.sweeps);
    stats.max_sweeps = std::max(stats.max_sweeps, res.sweeps);
    stats.max_rows = std::max(stats.max_rows, js.rows());
    if (!(res.residual <= stats.worst_residual)) stats.worst_residual = res.residual;
  }
  if (!js_qd.allFinite()) {
    // (before any body is placed: ODE aborts on a non-finite quaternion)
    for (size_t k = 0; k < js_body.size(); ++k) {
      if (std::isfinite(js_qd[Eigen::Index(k)])) continue;
      const Robot& r = robots[size_t(js_robot[k])];
      std::ostringstream s;
      if (js_dof[k] < 0)
        s << "robot '" << r.model.name << "' wrist '" << r.model.links[size_t(r.compliant_link)].name
          << "': non-finite velocity at t=" << time << " s; check the forces and the link inertias";
      else
        s << "robot '" << r.model.name << "' joint '" << r.model.dofJoint(js_dof[k]).name
          << "': non-finite joint velocity at t=" << time << " s; check the forces and the link inertias";
      divergence = s.str();
      break;
    }
    return false;
  }
  for (size_t i = 0; i < contacts.size(); ++i) {
    Contact& c = contacts[i];
    c.force = ContactForce(js, js_contacts[i]);
    c.normal_force = c.force.dot(c.normal);
  }
  // q+ = q + h qd+, then the bodies at FK(q+) moving with qd+
  for (size_t ri = 0; ri < robots.size(); ++ri) {
    Robot& r = robots[ri];
    for (size_t d = 0; d < js_of_dof[ri].size(); ++d) {
      const int k = js_of_dof[ri][d];
      if (k < 0) continue;
      r.qd[Eigen::Index(d)] = js_qd[k];
      r.q[Eigen::Index(d)] += h * js_qd[k];
    }
  }
  for (Robot& r : robots) {
    if (!r.arm_wrist) continue;
    Robot::ArmWrist& aw = *r.arm_wrist;
    for (int k = 0; k < aw.arm.forest().size(); ++k) {
      const int d = aw.arm.bodyDof(k);
      aw.qd[d] = js_qd[aw.js_first + k];
      aw.q[d] += h * aw.qd[d];
    }
  }
  integrateKinematic();
  jsPlace();
  js.velocities(js_qd);  // (jsPlace set js_fresh: the next step starts from here)
  // an arm wrist's compliant body at the shadow's FK, moving with it
  for (Robot& r : robots) {
    if (!r.arm_wrist) continue;
    const Robot::ArmWrist& aw = *r.arm_wrist;
    const Body& b = bodies[size_t(r.link_body[size_t(r.compliant_link)])];
    const Eigen::Isometry3d t = aw.fk[size_t(r.compliant_link)] * b.com_offset;
    const Eigen::Quaterniond qr(t.linear());
    const dQuaternion qo = {qr.w(), qr.x(), qr.y(), qr.z()};
    const Eigen::Vector3d v = js.pointVelocity(aw.js_tool, t.translation()), &w = js.w[size_t(aw.js_tool)];
    dBodySetPosition(b.body, t.translation().x(), t.translation().y(), t.translation().z());
    dBodySetQuaternion(b.body, qo);
    dBodySetLinearVel(b.body, v.x(), v.y(), v.z());
    dBodySetAngularVel(b.body, w.x(), w.y(), w.z());
  }
  for (size_t k = 0; k < js_body.size(); ++k) {
    if (js_dof[k] < 0) continue;  // an arm wrist (above)
    dBodyID body = bodies[size_t(js_body[k])].body;
    const Eigen::Vector3d& p = js.com[k];
    // (a quaternion: dBodySetRotation re-orthogonalises a rotation FK already made exact)
    const Eigen::Quaterniond qr(js.rot[k]);
    const dQuaternion qo = {qr.w(), qr.x(), qr.y(), qr.z()};
    dBodySetPosition(body, p.x(), p.y(), p.z());
    dBodySetQuaternion(body, qo);
    dBodySetLinearVel(body, js.v[k].x(), js.v[k].y(), js.v[k].z());
    dBodySetAngularVel(body, js.w[k].x(), js.w[k].y(), js.w[k].z());
  }
  return true;
}

// ---- World ------------------------------------------------------------------

World::World(const WorldOptions& options) : impl_(std::make_unique<Impl>(options)) {}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const WorldOptions& World::options() const { return impl_->opt; }

BodyId World::addBody(const BodySpec& spec) {
  Impl& m = *impl_;
  MassProps mass;
  if (spec.type == BodyType::kDynamic) {
    if (!(spec.mass > 0.0)) throw std::invalid_argument("World::addBody: '" + spec.name + "' needs a mass > 0");
    if (spec.inertia.isZero(0.0)) {
      MassProps unit;
      for (const CollisionShape& s : spec.shapes)
        unit = combine(unit, transformed(unitDensityProps(s.geometry, s.mesh), s.geometry.origin));
      if (unit.mass <= 0.0)
        throw std::invalid_argument("World::addBody: '" + spec.name + "' has no inertia and no shapes to derive it from");
      mass = unit;
      mass.inertia *= spec.mass / unit.mass;
      mass.mass = spec.mass;
    } else {
      mass = MassProps{spec.mass, spec.com, spec.inertia};
    }
  }
  const BodyId id = m.createBody(spec.name, m.internGroup(spec.group), spec.type, mass, spec.pose, -1);
  m.js_dirty = true;
  for (const CollisionShape& s : spec.shapes) {
    dGeomID g = m.createGeom(s.geometry, s.mesh);
    if (g) m.attachGeom(id, g, m.bodies[id].group, s.geometry.origin);
  }
  return id;
}

BodyId World::addGroundPlane(const std::string& group, double height) {
  Impl& m = *impl_;
  const BodyId id = m.createBody("ground", m.internGroup(group), BodyType::kStatic, MassProps{},
                                 Eigen::Isometry3d::Identity(), -1);
  dGeomID g = dCreatePlane(m.spaceFor(BodyType::kStatic), 0, 0, 1, height);
  m.geom_info.push_back(Impl::GeomInfo{id, m.bodies[id].group, Eigen::Isometry3d::Identity()});
  dGeomSetData(g, reinterpret_cast<void*>(static_cast<intptr_t>(m.geom_info.size() - 1)));
  m.bodies[id].geoms.push_back(g);  // planes are non-placeable: setBodyPose leaves them alone
  return id;
}

int World::numBodies() const { return static_cast<int>(impl_->bodies.size()); }

BodyId World::findBody(const std::string& name) const {
  for (size_t i = 0; i < impl_->bodies.size(); ++i)
    if (impl_->bodies[i].name == name) return static_cast<BodyId>(i);
  return -1;
}

const std::string& World::bodyName(BodyId id) const { return impl_->bodyAt(id).name; }
GroupId World::bodyGroup(BodyId id) const { return impl_->bodyAt(id).group; }
BodyType World::bodyType(BodyId id) const { return impl_->bodyAt(id).type; }
double World::bodyMass(BodyId id) const { return impl_->bodyAt(id).mass; }
int World::bodyRobot(BodyId id) const { return impl_->bodyAt(id).robot; }
Eigen::Isometry3d World::bodyPose(BodyId id) const {
  impl_->bodyAt(id);
  return impl_->pose(id);
}

Eigen::Vector3d World::pointVelocity(BodyId id, const Eigen::Vector3d& p) const {
  const Impl::Body& b = impl_->bodyAt(id);
  if (!b.body) return Eigen::Vector3d::Zero();
  dVector3 v;
  dBodyGetPointVel(b.body, p.x(), p.y(), p.z(), v);
  return vec(v);
}

void World::setBodyPose(BodyId id, const Eigen::Isometry3d& pose) {
  const Impl::Body& b = impl_->bodyAt(id);
  if (b.robot >= 0)
    throw std::invalid_argument("World::setBodyPose: '" + b.name + "' belongs to a robot; use setRobotConfiguration");
  if (b.geoms.size() == 1 && dGeomGetClass(b.geoms[0]) == dPlaneClass) return;
  impl_->setPose(id, pose);
}

void World::setBodyVelocity(BodyId id, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular) {
  const Impl::Body& b = impl_->bodyAt(id);
  if (b.robot >= 0)
    throw std::invalid_argument("World::setBodyVelocity: '" + b.name + "' belongs to a robot; set its joints instead");
  if (!b.body) return;
  // ODE wants the com velocity: v_com = v_origin + w x (com - origin)
  const Eigen::Isometry3d t = impl_->pose(id);
  const Eigen::Vector3d v = linear + angular.cross(t.linear() * b.com_offset.translation());
  dBodySetLinearVel(b.body, v.x(), v.y(), v.z());
  dBodySetAngularVel(b.body, angular.x(), angular.y(), angular.z());
  impl_->state_checked = false;
  impl_->js_fresh = false;
}

void World::addForce(BodyId id, const Eigen::Vector3d& f, const Eigen::Vector3d& p) {
  const Impl::Body& b = impl_->bodyAt(id);
  if (b.type != BodyType::kDynamic) return;
  dBodyAddForceAtPos(b.body, f.x(), f.y(), f.z(), p.x(), p.y(), p.z());
}

int World::addRobot(const RobotModel& model, const Eigen::Isometry3d& base_pose, const Eigen::VectorXd& q0,
                    const RobotOptions& options) {
  impl_->js_dirty = true;
  return impl_->addRobot(model, base_pose, q0, options);
}

int World::numRobots() const { return static_cast<int>(impl_->robots.size()); }
const RobotModel& World::robotModel(int robot) const { return impl_->robotAt(robot).model; }

BodyId World::linkBody(int robot, int link) const { return impl_->robotAt(robot).link_body.at(link); }

Eigen::Isometry3d World::linkPose(int robot, int link) const {
  const Impl::Robot& r = impl_->robotAt(robot);
  return impl_->pose(r.link_body.at(link)) * r.link_offset.at(link);
}

const Eigen::VectorXd& World::q(int robot) const { return impl_->robotAt(robot).q; }
const Eigen::VectorXd& World::qd(int robot) const { return impl_->robotAt(robot).qd; }
const Eigen::VectorXd& World::jointEfforts(int robot) const { return impl_->robotAt(robot).effort_out; }

void World::setJointTargets(int robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Impl::Robot& r = impl_->robotAt(robot);
  if (q.size() != r.q.size() || qd.size() != r.q.size())
    throw std::invalid_argument("World::setJointTargets: expected " + std::to_string(r.q.size()) + " values");
  r.q_target = q;
  r.qd_target = qd;
  r.elapsed = 0.0;
  r.since_placed = 0;
  if (r.options.kinematic) impl_->readJoints(r, true);
}

void World::setJointTargets(int robot, const Eigen::VectorXd& q) {
  setJointTargets(robot, q, Eigen::VectorXd::Zero(q.size()));
}

const Eigen::VectorXd& World::jointTargets(int robot) const { return impl_->robotAt(robot).q_target; }

void World::setServoGains(int robot, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd) {
  Impl::Robot& r = impl_->robotAt(robot);
  if (kp.size() != r.q.size() || kd.size() != r.q.size())
    throw std::invalid_argument("World::setServoGains: expected " + std::to_string(r.q.size()) + " values");
  r.kp = kp;
  r.kd = kd;
}

const Eigen::VectorXd& World::servoKp(int robot) const { return impl_->robotAt(robot).kp; }
const Eigen::VectorXd& World::servoKd(int robot) const { return impl_->robotAt(robot).kd; }

void World::setTeachMode(int robot, bool on) {
  Impl::Robot& r = impl_->robotAt(robot);
  if (r.teach == on || r.options.kinematic) return;  // a kinematic robot has no joints to release
  r.teach = on;
  for (const Impl::Dof& dof : r.dofs) {
    // ODE's joint motor at zero velocity with a force cap is Coulomb friction
    const double fmax = on ? r.options.teach_friction : 0.0;
    if (dof.hinge) {
      dJointSetHingeParam(dof.joint, dParamVel, 0.0);
      dJointSetHingeParam(dof.joint, dParamFMax, fmax);
    } else {
      dJointSetSliderParam(dof.joint, dParamVel, 0.0);
      dJointSetSliderParam(dof.joint, dParamFMax, fmax);
    }
  }
  if (!on) {
    r.q_target = r.q;
    r.qd_target.setZero();
  }
}

bool World::teachMode(int robot) const { return impl_->robotAt(robot).teach; }

void World::setRobotConfiguration(int robot, const Eigen::VectorXd& q) {
  Impl::Robot& r = impl_->robotAt(robot);
  if (q.size() != r.q.size())
    throw std::invalid_argument("World::setRobotConfiguration: expected " + std::to_string(r.q.size()) + " values");
  impl_->placeRobot(r, q);
  r.q = q;
  r.q_target = q;
  r.qd_target.setZero();
  r.elapsed = 0.0;
  r.since_placed = 0;
  if (r.arm_wrist) {
    r.arm_wrist->q = q;
    r.arm_wrist->qd.setZero();
  }
  impl_->readJoints(r, true);
}

void World::setRobotBasePose(int robot, const Eigen::Isometry3d& base_pose) {
  Impl::Robot& r = impl_->robotAt(robot);
  r.base = base_pose;
  r.since_placed = 0;
  const Eigen::VectorXd q = r.q;
  impl_->placeRobot(r, q);
  impl_->readJoints(r, true);
}

void World::setPerturbation(BodyId id, const Eigen::Vector3d& local_point, const Eigen::Vector3d& target_world,
                            double stiffness) {
  impl_->bodyAt(id);
  impl_->perturb = true;
  impl_->perturb_body = id;
  impl_->perturb_local = local_point;
  impl_->perturb_target = target_world;
  impl_->perturb_stiffness = std::max(0.0, stiffness);
}

void World::clearPerturbation() { impl_->perturb = false; }
bool World::hasPerturbation() const { return impl_->perturb; }

Eigen::Vector3d World::perturbationPoint() const {
  if (!impl_->perturb) return Eigen::Vector3d::Zero();
  return impl_->pose(impl_->perturb_body) * impl_->perturb_local;
}

Eigen::Vector3d World::perturbationTarget() const { return impl_->perturb_target; }

StepStatus World::step() { return impl_->step(); }
bool World::diverged() const { return impl_->diverged; }
const std::string& World::divergenceMessage() const { return impl_->divergence; }
double World::time() const { return impl_->time; }
uint64_t World::stepCount() const { return impl_->steps; }
bool World::jointSpaceActive() const { return impl_->js_active; }
void World::prepare() {
  if (impl_->js_dirty) impl_->decideJointSpace();
  if (impl_->js_refused) throw std::invalid_argument(impl_->stepper_reason);
}

const char* StepperName(Stepper s) {
  switch (s) {
    case Stepper::kAuto:
      return "auto";
    case Stepper::kJointSpace:
      return "joint_space";
    case Stepper::kOde:
      return "ode";
  }
  return "auto";
}

Stepper ParseStepper(const std::string& name) {
  for (Stepper s : {Stepper::kAuto, Stepper::kJointSpace, Stepper::kOde})
    if (name == StepperName(s)) return s;
  throw std::invalid_argument("unknown stepper '" + name + "' (expected auto, joint_space or ode)");
}
const SolverStats& World::solverStats() const { return impl_->stats; }
void World::resetSolverStats() { impl_->stats = SolverStats(); }
const std::string& World::stepperReason() const { return impl_->stepper_reason; }
int World::stepperChanges() const { return impl_->stepper_changes; }

uint64_t World::stateHash() const {
  uint64_t h = 14695981039346656037ull;
  for (const Impl::Body& b : impl_->bodies) {
    if (!b.body) continue;
    fnv(&h, dBodyGetPosition(b.body), 3);
    fnv(&h, dBodyGetQuaternion(b.body), 4);
    fnv(&h, dBodyGetLinearVel(b.body), 3);
    fnv(&h, dBodyGetAngularVel(b.body), 3);
  }
  return h;
}

GroupId World::groupId(const std::string& name) const {
  for (size_t i = 0; i < impl_->groups.size(); ++i)
    if (impl_->groups[i] == name) return static_cast<GroupId>(i);
  return -1;
}

const std::string& World::groupName(GroupId id) const { return impl_->groups.at(id); }

int World::groupCount() const { return int(impl_->groups.size()); }
int World::numGroups() const { return static_cast<int>(impl_->groups.size()); }

void World::setGroupsCollide(const std::string& a, const std::string& b, bool collide) {
  const GroupId ga = impl_->internGroup(a), gb = impl_->internGroup(b);
  const int cap = impl_->group_capacity;
  impl_->group_no_collide[ga * cap + gb] = impl_->group_no_collide[gb * cap + ga] = collide ? 0 : 1;
}

void World::setGroupCompliance(const std::string& group, double stiffness_N_m, double damping_N_s_m) {
  if (!(stiffness_N_m >= 0) || !(damping_N_s_m >= 0))
    throw std::invalid_argument("World::setGroupCompliance: stiffness and damping must be >= 0");
  if (stiffness_N_m == 0 && damping_N_s_m != 0)
    throw std::invalid_argument("World::setGroupCompliance: damping needs a stiffness (0 means rigid)");
  const GroupId g = impl_->internGroup(group);
  impl_->group_compliance[size_t(g)] = {stiffness_N_m, damping_N_s_m};
}

const std::vector<Contact>& World::contacts() const { return impl_->contacts; }

ContactTotal World::contactTotal(const std::string& group_a, const std::string& group_b) const {
  return contactTotal(groupId(group_a), groupId(group_b));
}

ContactTotal World::contactTotal(GroupId a, GroupId b) const {
  ContactTotal t;
  if (a < 0 || b < 0) return t;
  for (const Contact& c : impl_->contacts) {
    const bool forward = c.group_a == a && c.group_b == b;
    const bool backward = c.group_a == b && c.group_b == a;
    if (!forward && !backward) continue;
    t.force += c.normal_force;
    ++t.count;
    t.force_on_a += forward ? c.force : Eigen::Vector3d(-c.force);
  }
  return t;
}

int World::droppedContacts() const { return impl_->dropped; }
int World::skippedShapes() const { return impl_->skipped_shapes; }

}  // namespace tb
