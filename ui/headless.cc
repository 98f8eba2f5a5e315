#include "ui/headless.h"

#include <cmath>
#include <sstream>

#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/scene/scene_runtime.h"
#include "engine/scene/simulation.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/skeleton_draw.h"
#include "ui/gl.h"
#include "ui/panels/panels.h"

namespace tb {

bool ParseCameraOption(const std::string& text, CameraDesc* c) {
  if (text.empty() || text == "scene") return false;
  if (text == "iso") { c->yaw_deg = 45; c->pitch_deg = 30; return true; }
  if (text == "front") { c->yaw_deg = 0; c->pitch_deg = 10; return true; }
  if (text == "side") { c->yaw_deg = 90; c->pitch_deg = 10; return true; }
  if (text == "top") { c->yaw_deg = 0; c->pitch_deg = 89; return true; }
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      ThrowUserError("--camera", "", "'" + item + "' is not a number; use a preset (iso, front, side, top, scene) "
                                      "or yaw_deg,pitch_deg,distance[,tx,ty,tz]");
    }
  }
  if (v.size() != 3 && v.size() != 6)
    ThrowUserError("--camera", "", "expected 3 or 6 numbers (yaw_deg,pitch_deg,distance[,tx,ty,tz]), got " +
                                       std::to_string(v.size()));
  static const char* kNames[] = {"yaw_deg", "pitch_deg", "distance", "tx", "ty", "tz"};
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]) || std::abs(v[i]) > 1e6)
      ThrowUserError("--camera", kNames[i], "must be a finite number within +-1e6, got '" + std::to_string(v[i]) + "'");
  if (v[2] <= 0) ThrowUserError("--camera", "distance", "must be > 0");
  c->yaw_deg = v[0];
  c->pitch_deg = v[1];
  c->distance = v[2];
  if (v.size() == 6) c->target = Eigen::Vector3d(v[3], v[4], v[5]);
  return true;
}

namespace {

// The calibrated main-body skeleton of `show.frame`, placed beside the robot
// the scene's workflow names (its first link: the NAO's torso).
void AppendShownSkeleton(const Simulation& sim, const SkeletonShow& show, DrawList& list) {
  const SkeletonClip clip = LoadSkeletonClip(show.path);
  const SkeletonFrame* kept = nullptr;
  for (const SkeletonFrame& f : clip.frames)
    if (f.frame == show.frame || (show.frame < 0 && kept == nullptr)) kept = &f;
  if (kept == nullptr)
    ThrowUserError(show.path, show.frame < 0 ? "" : "frame " + std::to_string(show.frame),
                   clip.frames.empty() ? "the clip has no usable frame"
                                       : "not a kept frame (the clip has " + std::to_string(clip.info.frames) +
                                             " frames; kept: " + std::to_string(clip.frames.front().frame) + ".." +
                                             std::to_string(clip.frames.back().frame) + ", see skeleton info)");
  SkeletonJoints calibrated;
  if (CalibrateSkeleton(kept->joints, calibrated) != CalibrationStatus::kOk)
    ThrowUserError(show.path, show.frame < 0 ? "" : "frame " + std::to_string(show.frame), "degenerate skeleton (cannot be calibrated)");
  const SceneDesc& desc = sim.scene().desc();
  const int robot = desc.workflow.robot.empty() ? -1 : sim.findRobot(desc.workflow.robot);
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.translation() = Eigen::Vector3d(0, 0, 1);
  double shoulder_width = 0.4;  // a person's, without a robot to scale to
  if (robot >= 0) {
    torso = sim.world().linkPose(robot, 0);
    try {  // a NAO: its shoulder points' distance (0.196 m)
      NaoArmKinematics nao(sim.world().robotModel(robot));
      std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount> points;
      nao.armPoints(Eigen::VectorXd::Zero(kNaoArmJointCount), points);
      shoulder_width = (points[kUpperLeft][0] - points[kUpperRight][0]).norm();
    } catch (const UserError&) {
      shoulder_width = 0.35;  // another robot: about a small adult's
    }
  }
  AppendSkeletonDraw(calibrated, SkeletonBesideRobot(calibrated, torso, shoulder_width), list);
}

}  // namespace

Image RenderSimulation(const Simulation& sim, Renderer& renderer, OffscreenTarget& target,
                       const std::string& camera_option, const SkeletonShow* skeleton) {
  const SceneRuntime& scene = sim.scene();
  CameraDesc cam = scene.desc().camera;
  ParseCameraOption(camera_option, &cam);
  DrawList list;
  sim.appendDrawList(list, false);
  if (skeleton != nullptr) AppendShownSkeleton(sim, *skeleton, list);
  RenderSettings settings;
  settings.light_direction = scene.desc().light_direction;
  settings.ground_grid = scene.desc().ground;
  scene.bounds(list, &settings.scene_center, &settings.scene_radius);
  target.bind();
  renderer.render(list, scene.meshes(), OrbitCamera(cam), settings, 0, 0, target.width(), target.height());
  Image img;
  img.width = target.width();
  img.height = target.height();
  img.rgba = target.readPixels();
  return img;
}

Image RenderScene(const std::string& scene_path, int width, int height, const std::string& camera_option,
                  const SkeletonShow* skeleton) {
  Simulation sim(LoadScene(scene_path));
  CameraDesc cam = sim.scene().desc().camera;
  ParseCameraOption(camera_option, &cam);  // a bad --camera before the GL context
  EglContext egl;
  OffscreenTarget target(width, height);
  Renderer renderer;
  return RenderSimulation(sim, renderer, target, camera_option, skeleton);
}

HeadlessWorkbench::HeadlessWorkbench(int width, int height, const Workbench::Options& options)
    : width_(width), height_(height) {
  egl_ = std::make_unique<EglContext>();
  target_ = std::make_unique<OffscreenTarget>(width, height);
  target_->bind();
  workbench_ = std::make_unique<Workbench>(options);
}

HeadlessWorkbench::~HeadlessWorkbench() {
  egl_->makeCurrent();
  workbench_.reset();
  target_.reset();
}

bool HeadlessWorkbench::frame(InputFrame in) {
  in.window_width = in.framebuffer_width = width_;
  in.window_height = in.framebuffer_height = height_;
  target_->bind();
  last_ = in;
  last_.wheel = 0;
  last_.chars.clear();
  return workbench_->frame(in);
}

void HeadlessWorkbench::moveMouse(double x, double y, bool left, bool right) {
  InputFrame in = last_;
  in.mouse_x = x;
  in.mouse_y = y;
  in.mouse_down[0] = left;
  in.mouse_down[1] = right;
  frame(in);
}

void HeadlessWorkbench::click(double x, double y) {
  moveMouse(x, y, false);
  moveMouse(x, y, true);
  moveMouse(x, y, false);
}

void HeadlessWorkbench::drag(double x0, double y0, double x1, double y1, int steps, int button) {
  moveMouse(x0, y0, false, false);
  moveMouse(x0, y0, button == 0, button == 1);
  for (int i = 1; i <= steps; ++i) {
    double t = double(i) / steps;
    moveMouse(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, button == 0, button == 1);
  }
  moveMouse(x1, y1, false, false);
}

Image HeadlessWorkbench::capture() {
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgba = target_->readPixels();
  return img;
}

}  // namespace tb
