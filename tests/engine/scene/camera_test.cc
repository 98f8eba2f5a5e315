#include "engine/scene/camera.h"

#include <gtest/gtest.h>

namespace tb {
namespace {

TEST(CameraTest, CentrePixelRayPointsAtTheTarget) {
  CameraDesc d;
  d.target = {0.2, -0.1, 0.5};
  d.distance = 3;
  d.yaw_deg = 30;
  d.pitch_deg = 20;
  OrbitCamera cam(d);
  // eye at distance 3 from the target
  EXPECT_NEAR((cam.eye() - d.target).norm(), 3.0, 1e-12);
  // pitch 20 deg: the eye is 3 sin(20 deg) above the target
  EXPECT_NEAR(cam.eye().z() - d.target.z(), 3 * std::sin(20 * M_PI / 180), 1e-12);
  // for an even-sized viewport the centre lies between pixels (w/2 - 0.5)
  Ray r = cam.rayThroughPixel(399.5, 299.5, 800, 600);
  Eigen::Vector3d to_target = (d.target - cam.eye()).normalized();
  EXPECT_NEAR(r.direction.dot(to_target), 1.0, 1e-12);
}

TEST(CameraTest, ProjectInvertsRayThroughPixel) {
  OrbitCamera cam;
  for (double x : {10.0, 400.0, 790.0})
    for (double y : {5.0, 300.0, 595.0}) {
      Ray r = cam.rayThroughPixel(x, y, 800, 600);
      Eigen::Vector2d px;
      ASSERT_TRUE(cam.project(r.origin + 2.5 * r.direction, 800, 600, &px));
      EXPECT_NEAR(px.x(), x, 1e-3);
      EXPECT_NEAR(px.y(), y, 1e-3);
    }
}

TEST(CameraTest, FrameFitsTheSphereInTheVerticalFieldOfView) {
  OrbitCamera cam;
  cam.frame({1, 2, 3}, 0.5);
  EXPECT_TRUE(cam.target().isApprox(Eigen::Vector3d(1, 2, 3)));
  // sphere of radius r subtends the half fov at distance r / sin(fov/2) (5 % margin)
  EXPECT_NEAR(cam.distance(), 0.5 / std::sin(22.5 * M_PI / 180) * 1.05, 1e-9);
}

}  // namespace
}  // namespace tb
