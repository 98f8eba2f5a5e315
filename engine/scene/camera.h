// An orbit camera (target, distance, yaw, pitch) and the view/projection
// math and cursor rays that rendering and mouse picking share.
#pragma once

#include <Eigen/Geometry>

#include "engine/scene/scene.h"

namespace tb {

struct Ray {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;  // unit
};

// Right-handed view matrix looking from `eye` at `target`; `up_hint` need not
// be orthogonal (a hint parallel to the view direction falls back to x).
Eigen::Matrix4f LookAtMatrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                             const Eigen::Vector3d& up_hint = Eigen::Vector3d::UnitZ());

class OrbitCamera {
 public:
  OrbitCamera() = default;
  explicit OrbitCamera(const CameraDesc& d) { set(d); }
  void set(const CameraDesc& d);
  CameraDesc desc() const;

  // Mouse gestures, in pixels of a viewport `height_px` tall.
  void rotate(double dx_px, double dy_px);             // left drag
  void pan(double dx_px, double dy_px, double height_px);  // right/middle drag
  void zoom(double wheel_steps);                       // wheel: > 0 moves closer
  // Fits a bounding sphere in view, keeping the viewing direction.
  void frame(const Eigen::Vector3d& center, double radius);

  Eigen::Vector3d eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(double aspect) const;
  double nearPlane() const { return std::max(0.01, distance_ * 0.01); }
  double farPlane() const { return distance_ * 20.0 + 50.0; }
  // Ray from the eye through pixel (x, y) of a width x height viewport, y down.
  Ray rayThroughPixel(double x, double y, double width, double height) const;
  // Projects a world point to pixel coordinates (y down); false when behind.
  bool project(const Eigen::Vector3d& p, double width, double height, Eigen::Vector2d* px) const;

  Eigen::Vector3d target() const { return target_; }
  double distance() const { return distance_; }
  double yawDeg() const { return yaw_deg_; }
  double pitchDeg() const { return pitch_deg_; }
  // Raises the pitch so the eye is not below the floor (z = 0); rotate and
  // zoom call it.
  void keepAboveFloor();
  double fovDeg() const { return fov_deg_; }

 private:
  Eigen::Vector3d target_ = Eigen::Vector3d(0, 0, 0.5);
  double distance_ = 3.0, yaw_deg_ = 45.0, pitch_deg_ = 25.0, fov_deg_ = 45.0;
};

}  // namespace tb
