#include "engine/scene/camera.h"

#include <algorithm>
#include <cmath>

namespace tb {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

void OrbitCamera::set(const CameraDesc& d) {
  target_ = d.target;
  distance_ = d.distance;
  yaw_deg_ = d.yaw_deg;
  pitch_deg_ = std::clamp(d.pitch_deg, -89.0, 89.0);
  fov_deg_ = d.fov_deg;
}

CameraDesc OrbitCamera::desc() const {
  CameraDesc d;
  d.target = target_;
  d.distance = distance_;
  d.yaw_deg = yaw_deg_;
  d.pitch_deg = pitch_deg_;
  d.fov_deg = fov_deg_;
  return d;
}

void OrbitCamera::rotate(double dx, double dy) {
  yaw_deg_ -= dx * 0.3;
  yaw_deg_ = std::fmod(yaw_deg_, 360.0);
  pitch_deg_ = std::clamp(pitch_deg_ + dy * 0.3, -89.0, 89.0);
  keepAboveFloor();
}

void OrbitCamera::keepAboveFloor() {
  // the eye stays 2 cm above the floor (z = 0): a view from below the ground
  // shows nothing and is hard to get out of
  const double s = std::clamp((0.02 - target_.z()) / std::max(distance_, 1e-9), -1.0, 1.0);
  pitch_deg_ = std::clamp(std::max(pitch_deg_, std::asin(s) / kDeg), -89.0, 89.0);
}

void OrbitCamera::pan(double dx, double dy, double height_px) {
  // move the target so the point under the cursor follows it
  double world_per_px = 2.0 * distance_ * std::tan(fov_deg_ * kDeg / 2) / std::max(1.0, height_px);
  Eigen::Vector3d fwd = (target_ - eye()).normalized();
  Eigen::Vector3d right = fwd.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Vector3d up = right.cross(fwd);
  target_ += (-dx * right + dy * up) * world_per_px;
}

void OrbitCamera::zoom(double steps) {
  distance_ = std::clamp(distance_ * std::pow(0.9, steps), 0.05, 500.0);
  keepAboveFloor();
}

void OrbitCamera::frame(const Eigen::Vector3d& center, double radius) {
  target_ = center;
  distance_ = std::max(0.1, radius / std::sin(fov_deg_ * kDeg / 2) * 1.05);
}

Eigen::Vector3d OrbitCamera::eye() const {
  double y = yaw_deg_ * kDeg, p = pitch_deg_ * kDeg;
  // the eye sits opposite the viewing direction
  Eigen::Vector3d dir(std::cos(p) * std::cos(y), std::cos(p) * std::sin(y), -std::sin(p));
  return target_ - distance_ * dir;
}

Eigen::Matrix4f LookAtMatrix(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up_hint) {
  Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d up = std::abs(f.dot(up_hint.normalized())) > 0.999 ? Eigen::Vector3d::UnitX() : up_hint;
  Eigen::Vector3d s = f.cross(up).normalized();
  Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Eigen::Matrix4f OrbitCamera::view() const { return LookAtMatrix(eye(), target_); }

Eigen::Matrix4f OrbitCamera::projection(double aspect) const {
  double n = nearPlane(), f = farPlane();
  double t = 1.0 / std::tan(fov_deg_ * kDeg / 2);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2 * f * n / (n - f);
  p(3, 2) = -1;
  return p.cast<float>();
}

Ray OrbitCamera::rayThroughPixel(double x, double y, double width, double height) const {
  double ndc_x = 2.0 * (x + 0.5) / width - 1.0;
  double ndc_y = 1.0 - 2.0 * (y + 0.5) / height;
  double t = std::tan(fov_deg_ * kDeg / 2);
  Eigen::Vector3d e = eye();
  Eigen::Vector3d f = (target_ - e).normalized();
  Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Vector3d u = s.cross(f);
  Eigen::Vector3d d = f + ndc_x * t * (width / height) * s + ndc_y * t * u;
  return {e, d.normalized()};
}

bool OrbitCamera::project(const Eigen::Vector3d& p, double width, double height, Eigen::Vector2d* px) const {
  Eigen::Vector4f clip = projection(width / height) * view() * Eigen::Vector4f(float(p.x()), float(p.y()), float(p.z()), 1.0f);
  if (clip.w() <= 1e-6f) return false;
  double nx = clip.x() / clip.w(), ny = clip.y() / clip.w();
  *px = Eigen::Vector2d((nx + 1) / 2 * width - 0.5, (1 - ny) / 2 * height - 0.5);
  return true;
}

}  // namespace tb
