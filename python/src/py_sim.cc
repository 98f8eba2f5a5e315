// teachbench.Simulation: a scene's engine Simulation (the one `teachbench sim`
// steps), its joints, links and contacts, and its 3D view rendered headless
// (EGL) on one render thread the module keeps.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/scene/sim_report.h"
#include "engine/scene/simulation.h"
#include "python/src/common.h"
#include "ui/egl_context.h"
#include "ui/headless.h"
#include "ui/renderer.h"

namespace tbpy {

namespace {

// ---- rendering: every GL call on one thread, which owns the EGL context ----

class RenderThread {
 public:
  static RenderThread& get() {
    static RenderThread* t = new RenderThread();  // stopped by the module's atexit hook, never destroyed
    return *t;
  }
  // Runs `job` on the render thread and waits for it (the GIL released by the caller).
  void run(const std::function<void()>& job) {
    std::exception_ptr error;
    bool finished = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (stopped_) throw std::runtime_error("teachbench: the render thread has stopped (the interpreter is exiting)");
      if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
      jobs_.push_back([&] {
        try {
          job();
        } catch (...) {
          error = std::current_exception();
        }
        std::lock_guard<std::mutex> l(mutex_);
        finished = true;
        done_.notify_all();
      });
      wake_.notify_all();
      done_.wait(lock, [&] { return finished; });
    }
    if (error) std::rethrow_exception(error);
  }
  // The renderer state of simulation `key`, made on first use (render thread only).
  struct Target {
    std::unique_ptr<tb::Renderer> renderer;
    std::unique_ptr<tb::OffscreenTarget> target;
  };
  Target& target(const void* key) { return targets_[key]; }
  tb::EglContext& context() {
    if (!egl_) egl_ = std::make_unique<tb::EglContext>();
    egl_->makeCurrent();
    return *egl_;
  }
  // Frees a simulation's renderer (its GL objects) on the render thread.
  void forget(const void* key) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!thread_.joinable() || stopped_) return;
    }
    run([this, key] {
      auto it = targets_.find(key);
      if (it == targets_.end()) return;
      if (egl_) egl_->makeCurrent();
      targets_.erase(it);
    });
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopped_) return;
      if (thread_.joinable()) {
        jobs_.push_back([this] {
          if (egl_) egl_->makeCurrent();
          targets_.clear();
          egl_.reset();
        });
      }
      stopped_ = true;
      wake_.notify_all();
    }
    if (thread_.joinable()) thread_.join();
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return !jobs_.empty() || stopped_; });
      while (!jobs_.empty()) {
        std::function<void()> job = std::move(jobs_.front());
        jobs_.pop_front();
        lock.unlock();
        job();
        lock.lock();
      }
      if (stopped_) return;
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<std::function<void()>> jobs_;
  std::thread thread_;
  bool stopped_ = false;
  std::unique_ptr<tb::EglContext> egl_;
  std::map<const void*, Target> targets_;
};

// ---- the simulation ---------------------------------------------------------

// How many threads are inside a step slice at once, and the most there were
// (the test that simulations on two threads step in parallel reads it).
std::atomic<int> g_stepping{0}, g_stepping_peak{0};
struct StepperCount {
  StepperCount() {
    const int now = ++g_stepping;
    int peak = g_stepping_peak.load();
    while (now > peak && !g_stepping_peak.compare_exchange_weak(peak, now)) {
    }
  }
  ~StepperCount() { --g_stepping; }
};

class PySimulation {
 public:
  PySimulation(const std::string& scene, const py::object& stepper, const py::object& timestep) {
    tb::SimulationOptions so;
    if (!timestep.is_none()) {
      so.timestep = ToVector(py::make_tuple(timestep), "timestep", 1)[0];
      tb::CheckSimTimestep(so.timestep);
    }
    if (!stepper.is_none()) {
      // the CLI's --stepper: auto (the scene's rule), joint_space (refused
      // with the reason when the scene cannot) or ode
      const std::string s = py::str(stepper).cast<std::string>();
      try {
        so.stepper = tb::ParseStepper(s);
      } catch (const std::invalid_argument& e) {
        tb::ThrowUserError("stepper", "", e.what());
      }
    }
    {
      py::gil_scoped_release release;
      path_ = tb::CheckedScenePath(scene);
      sim_ = std::make_unique<tb::Simulation>(tb::LoadScene(path_), so);
    }
    options_ = so;
  }
  ~PySimulation() {
    if (rendered_) {
      py::gil_scoped_release release;
      RenderThread::get().forget(this);
    }
  }

  // One thread at a time: the GIL is released while stepping, so another
  // Python thread may call in. Waits without the GIL.
  class Lock {
   public:
    explicit Lock(PySimulation& s) : lock_(s.mutex_, std::defer_lock) {
      if (!lock_.try_lock()) {
        py::gil_scoped_release release;
        lock_.lock();
      }
    }

   private:
    std::unique_lock<std::mutex> lock_;
  };

  int64_t step(int64_t n, const py::object& progress) {
    if (n < 0) tb::ThrowUserError("step", "n", "must be >= 0, got " + std::to_string(n));
    Lock lock(*this);
    int64_t done = 0;
    bool diverged = false;
    // Slices of at most ~10 ms of wall time without the GIL; between them
    // Ctrl-C (KeyboardInterrupt) and the progress callable get their turn.
    const auto t_start = std::chrono::steady_clock::now();
    while (done < n && !diverged) {
      {
        py::gil_scoped_release release;
        StepperCount inside;
        const auto t0 = std::chrono::steady_clock::now();
        const auto budget = std::chrono::milliseconds(10);
        int64_t k = 0;
        while (done < n) {
          if (sim_->step() == tb::StepStatus::kDiverged) {
            diverged = true;
            break;
          }
          ++done;
          // the clock every 16 steps: a call per step would cost more than a small step
          if ((++k & 15) == 0 && std::chrono::steady_clock::now() - t0 > budget) break;
        }
      }
      if (done < n && !diverged) {
        CheckSignals();
        if (!progress.is_none()) progress(double(done) / double(n));
      }
    }
    wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    steps_ += done;
    if (diverged) throw tb::UserError(tb::SimDivergenceMessage(path_, *sim_));
    if (!progress.is_none() && n > 0) progress(1.0);
    return done;
  }

  int robotIndex(const std::string& name) const {
    const int r = sim_->findRobot(name);
    if (r < 0) {
      std::string names;
      for (int i = 0; i < sim_->numRobots(); ++i) names += (i ? ", " : "") + sim_->robot(i).desc.name;
      tb::ThrowUserError(path_, "robot '" + name + "'", "not in the scene (robots: " + names + ")");
    }
    return r;
  }
  int worldRobot(const std::string& name) const { return sim_->robot(robotIndex(name)).world_index; }
  std::vector<std::string> jointNames(const std::string& robot) const {
    const tb::RobotModel& m = sim_->robot(robotIndex(robot)).model;
    std::vector<std::string> out;
    for (int d = 0; d < m.numDofs(); ++d) out.push_back(m.dofJoint(d).name);
    return out;
  }
  std::string jointList(const std::string& robot) const {
    std::string s;
    for (const std::string& n : jointNames(robot)) s += (s.empty() ? "" : ", ") + n;
    return s;
  }

  tb::Simulation& sim() { return *sim_; }
  const std::string& path() const { return path_; }
  const tb::SimulationOptions& options() const { return options_; }
  std::string stepper() const { return sim_->stepperName(); }
  int64_t steps() const { return steps_; }
  double wall() const { return wall_s_; }
  void reset() {
    sim_->reset();
    steps_ = 0;
    wall_s_ = 0;
  }

  py::array_t<uint8_t> render(int width, int height, const std::string& camera) {
    if (width < 16 || width > 8192)
      tb::ThrowUserError("--width", "", std::to_string(width) + " is out of range; use 16..8192 pixels");
    if (height < 16 || height > 8192)
      tb::ThrowUserError("--height", "", std::to_string(height) + " is out of range; use 16..8192 pixels");
    tb::CameraDesc check;
    tb::ParseCameraOption(camera, &check);  // a bad camera before any GL
    Lock lock(*this);
    tb::Image img;
    {
      py::gil_scoped_release release;
      RenderThread& rt = RenderThread::get();
      rt.run([&] {
        rt.context();
        RenderThread::Target& t = rt.target(this);
        if (!t.renderer) t.renderer = std::make_unique<tb::Renderer>();
        if (!t.target || t.target->width() != width || t.target->height() != height)
          t.target = std::make_unique<tb::OffscreenTarget>(width, height);
        img = tb::RenderSimulation(*sim_, *t.renderer, *t.target, camera);
      });
      rendered_ = true;
    }
    py::array_t<uint8_t> out({py::ssize_t(height), py::ssize_t(width), py::ssize_t(3)});
    uint8_t* dst = out.mutable_data();
    const uint8_t* src = img.rgba.data();
    for (size_t i = 0, n = size_t(width) * size_t(height); i < n; ++i) {
      dst[3 * i] = src[4 * i];
      dst[3 * i + 1] = src[4 * i + 1];
      dst[3 * i + 2] = src[4 * i + 2];
    }
    return out;
  }

 private:
  std::unique_ptr<tb::Simulation> sim_;
  std::string path_;
  tb::SimulationOptions options_;
  std::mutex mutex_;
  int64_t steps_ = 0;
  double wall_s_ = 0;
  bool rendered_ = false;
};

py::array_t<double> Vec3(const Eigen::Vector3d& v) { return ToNumpy(Eigen::VectorXd(v)); }

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<PySimulation> c(m, "Simulation", R"doc(
A scene running in the engine's physics (the simulation `teachbench sim` steps).

Simulation(scene, stepper=None, timestep=None)

scene: a bundled scene name ("bed_bathing", "zeno_ami", "nao_teaching", ...)
    or the path of a scene file.
stepper: None or "auto" (the scene's rule: fixed-base robots in joint
    coordinates unless a free body hands the world to ODE), "joint_space"
    (refused with the reason when the scene cannot) or "ode" (ODE's maximal
    coordinates), as `teachbench sim --stepper`.
timestep: the physics step in seconds, (0, 0.05]; default 0.001 (as `sim --dt`).

Units are SI: m, rad, s, N. Joint arrays are float64 copies. The GIL is
released while stepping and rendering, so simulations on several Python
threads step in parallel; one simulation serves one call at a time.
Raises teachbench.Error for a missing or broken scene file.)doc");
  c.def(py::init([](const py::object& scene, const py::object& stepper, const py::object& timestep) {
          return std::make_unique<PySimulation>(PathString(scene), stepper, timestep);
        }),
        py::arg("scene"), py::kw_only(), py::arg("stepper") = py::none(), py::arg("timestep") = py::none());
  c.def("step", &PySimulation::step, py::arg("n") = 1, py::kw_only(), py::arg("progress") = py::none(), R"doc(
Runs n physics steps (n x timestep simulated seconds) and returns how many ran.

The GIL is released while stepping; Ctrl-C stops within about 10 ms with
KeyboardInterrupt (the steps done stay done). progress: None or a callable
given the fraction done (0..1) about every 10 ms of wall time.
Raises teachbench.Error when the physics diverges (the message names the body).)doc");
  c.def_property_readonly("time", [](PySimulation& s) {
    PySimulation::Lock l(s);
    return s.sim().world().time();
  }, "Simulated time since the start or the last reset(), in seconds.");
  c.def_property_readonly("timestep", [](PySimulation& s) { return s.options().timestep; },
                          "The physics step, in seconds.");
  c.def_property_readonly("stepper", &PySimulation::stepper,
                          "Who steps this world: \"joint_space\" or \"ode\" (see the class doc).");
  c.def_property_readonly("steps", [](PySimulation& s) {
    PySimulation::Lock l(s);
    return s.sim().world().stepCount();
  }, "Physics steps since the start or the last reset().");
  c.def_property_readonly("scene", [](PySimulation& s) { return s.sim().scene().desc().name; },
                          "The scene's name (its file's \"name\").");
  c.def_property_readonly("scene_path", &PySimulation::path, "The scene file that was loaded.");
  c.def("state_hash", [](PySimulation& s) {
    PySimulation::Lock l(s);
    return tb::StateHashHex(s.sim().world().stateHash());
  }, "The physics state's hash (16 hex digits), as `teachbench sim --json` prints it after the same steps.");
  c.def("report", [](PySimulation& s) {
    PySimulation::Lock l(s);
    return JsonToPy(tb::SimReportJson(s.sim(), s.steps(), s.wall()));
  }, R"doc(
The dict `teachbench sim SCENE --json` prints, for the steps run since the
start or the last reset(): scene, steps, sim_time_s, wall_time_s (the time
spent in step(), s), real_time_factor, diverged, state_hash and contacts
per group pair (steps_in_contact, max_force_N, mean_force_N).)doc");
  c.def("reset", [](PySimulation& s) {
    PySimulation::Lock l(s);
    s.reset();
  }, "Rebuilds the world at the scene's initial state (time 0).");
  c.def_property_readonly("robots", [](PySimulation& s) {
    std::vector<std::string> out;
    for (int i = 0; i < s.sim().numRobots(); ++i) out.push_back(s.sim().robot(i).desc.name);
    return out;
  }, "The scene's robot names, e.g. [\"sawyer\"].");
  c.def("joint_names", &PySimulation::jointNames, py::arg("robot"),
        "The robot's moving joints (one per degree of freedom) in the order of its joint arrays.");
  c.def("link_names", [](PySimulation& s, const std::string& robot) {
    const tb::RobotModel& m = s.sim().robot(s.robotIndex(robot)).model;
    std::vector<std::string> out;
    for (const auto& l : m.links) out.push_back(l.name);
    return out;
  }, py::arg("robot"), "The robot's links (URDF names).");
  c.def("joint_positions", [](PySimulation& s, const std::string& robot) {
    PySimulation::Lock l(s);
    return ToNumpy(Eigen::VectorXd(s.sim().world().q(s.worldRobot(robot))));
  }, py::arg("robot"), "Joint positions, float64 (n,), in rad (m for prismatic joints): a copy.");
  c.def("joint_velocities", [](PySimulation& s, const std::string& robot) {
    PySimulation::Lock l(s);
    return ToNumpy(Eigen::VectorXd(s.sim().world().qd(s.worldRobot(robot))));
  }, py::arg("robot"), "Joint velocities, float64 (n,), in rad/s (m/s): a copy.");
  c.def("joint_targets", [](PySimulation& s, const std::string& robot) {
    PySimulation::Lock l(s);
    return ToNumpy(Eigen::VectorXd(s.sim().world().jointTargets(s.worldRobot(robot))));
  }, py::arg("robot"), "The servo set points, float64 (n,), in rad (m).");
  c.def("joint_efforts", [](PySimulation& s, const std::string& robot) {
    PySimulation::Lock l(s);
    return ToNumpy(Eigen::VectorXd(s.sim().world().jointEfforts(s.worldRobot(robot))));
  }, py::arg("robot"), "The servo torques of the last step, float64 (n,), in N m (N for prismatic joints).");
  c.def("set_joint_targets", [](PySimulation& s, const std::string& robot, const py::object& q, const py::object& qd) {
    const int r = s.worldRobot(robot);
    const Eigen::Index n = s.sim().world().q(r).size();
    const Eigen::VectorXd target = ToVector(q, "set_joint_targets: q", n, s.jointList(robot));
    PySimulation::Lock l(s);
    if (qd.is_none()) {
      s.sim().world().setJointTargets(r, target);
    } else {
      s.sim().world().setJointTargets(r, target, ToVector(qd, "set_joint_targets: qd", n, s.jointList(robot)));
    }
  }, py::arg("robot"), py::arg("q"), py::arg("qd") = py::none(), R"doc(
Sets the servo targets from the next step on: q in rad (m), float64 (n,) in
joint_names order; qd (rad/s) the velocity feed-forward, default zeros.
Raises teachbench.Error for another shape, a non-numeric dtype or NaN/inf.)doc");
  c.def("set_joint_positions", [](PySimulation& s, const std::string& robot, const py::object& q) {
    const int r = s.robotIndex(robot);
    const Eigen::Index n = s.sim().world().q(s.worldRobot(robot)).size();
    const Eigen::VectorXd v = ToVector(q, "set_joint_positions: q", n, s.jointList(robot));
    PySimulation::Lock l(s);
    s.sim().setJointPositions(r, v);
  }, py::arg("robot"), py::arg("q"),
        "Teleports the robot to q (rad or m, zero velocity); the targets follow, so it holds there.");
  c.def("link_pose", [](PySimulation& s, const std::string& robot, const std::string& link) {
    const int r = s.robotIndex(robot);
    const tb::RobotModel& m = s.sim().robot(r).model;
    const int li = m.linkIndex(link);
    if (li < 0) {
      std::string names;
      for (const auto& l : m.links) names += (names.empty() ? "" : ", ") + l.name;
      tb::ThrowUserError(s.path(), "robot '" + robot + "', link '" + link + "'", "no such link (links: " + names + ")");
    }
    PySimulation::Lock l(s);
    const Eigen::Isometry3d p = s.sim().world().linkPose(s.sim().robot(r).world_index, li);
    const Eigen::Quaterniond qt(p.rotation());
    Eigen::VectorXd quat(4);
    quat << qt.w(), qt.x(), qt.y(), qt.z();
    return py::make_tuple(Vec3(p.translation()), ToNumpy(quat));
  }, py::arg("robot"), py::arg("link"), R"doc(
The link frame in the world: (position (3,) in m, quaternion (4,) w x y z).)doc");
  c.def("contacts", [](PySimulation& s) {
    PySimulation::Lock l(s);
    const tb::World& w = s.sim().world();
    py::list out;
    for (const tb::Contact& k : w.contacts()) {
      py::dict d;
      d["bodies"] = py::make_tuple(w.bodyName(k.body_a), w.bodyName(k.body_b));
      d["groups"] = py::make_tuple(w.groupName(k.group_a), w.groupName(k.group_b));
      d["position"] = Vec3(k.position);
      d["normal"] = Vec3(k.normal);
      d["depth_m"] = k.depth;
      d["force_N"] = Vec3(k.force);
      d["normal_force_N"] = k.normal_force;
      out.append(d);
    }
    return out;
  }, R"doc(
The contact points of the last step, a list of dicts: bodies (a, b), groups
(a, b), position (3,) m and normal (3,) unit (from b towards a) in the world,
depth_m (penetration), force_N (3,) on a from b and normal_force_N (N).)doc");
  c.def("render", &PySimulation::render, py::kw_only(), py::arg("width") = 640, py::arg("height") = 480,
        py::arg("camera") = "iso", R"doc(
The 3D view as uint8 RGB (height, width, 3), rendered headless (EGL), as
`teachbench render` draws it. camera: a preset ("scene", "iso", "front",
"side", "top") or "yaw_deg,pitch_deg,distance[,tx,ty,tz]"; width and height
in pixels, 16..8192. The GIL is released while it renders.)doc");
  c.def("__repr__", [](PySimulation& s) {
    return "<teachbench.Simulation '" + s.sim().scene().desc().name + "' t=" + std::to_string(s.sim().world().time()) +
           " s>";
  });
  m.def("_bench_steps_in_cpp", [](PySimulation& s, int64_t n) {
    PySimulation::Lock l(s);
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    for (int64_t i = 0; i < n; ++i) s.sim().step();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }, "Benchmarks only: n steps in one C++ loop, returns the wall seconds (bench/python_bench.py's baseline).");
  m.def("_stepping_peak", [](bool reset) {
    const int peak = g_stepping_peak.load();
    if (reset) g_stepping_peak.store(0);
    return peak;
  }, py::arg("reset") = false,
        "Tests only: the most threads that were inside Simulation.step's GIL-free slices at once (reset: start again).");
  m.def("_stop_render_thread", [] {
    py::gil_scoped_release release;
    RenderThread::get().stop();
  }, "Stops the render thread (the package's atexit hook).");
}

}  // namespace tbpy
