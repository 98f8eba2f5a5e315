#include "engine/scene/draw_list.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/scene/camera.h"

namespace tb {
namespace {

TEST(PickingTest, RayThroughKnownPixelHitsExpectedObject) {
  MeshLibrary lib;
  int box = lib.add(MakeBox({0.2, 0.2, 0.2}));
  int sphere = lib.add(MakeSphere(0.1));
  DrawList list;
  DrawItem a;
  a.mesh = box;
  a.model.block<3, 1>(0, 3) = Eigen::Vector3f(0, -0.5, 0.1);
  a.pick_id = 7;
  DrawItem b;
  b.mesh = sphere;
  b.model.block<3, 1>(0, 3) = Eigen::Vector3f(0, 0.5, 0.1);
  b.pick_id = 9;
  list.items = {a, b};

  CameraDesc d;
  d.target = {0, 0, 0.1};
  d.distance = 3;
  d.yaw_deg = 0;   // looking along +x, so +y is to the left of the image
  d.pitch_deg = 0;
  OrbitCamera cam(d);
  Eigen::Vector2d px_box, px_sphere;
  ASSERT_TRUE(cam.project({0, -0.5, 0.1}, 640, 480, &px_box));
  ASSERT_TRUE(cam.project({0, 0.5, 0.1}, 640, 480, &px_sphere));
  EXPECT_GT(px_box.x(), 320);  // -y is on the right
  EXPECT_LT(px_sphere.x(), 320);

  Ray r = cam.rayThroughPixel(px_box.x(), px_box.y(), 640, 480);
  PickHit h = PickRay(list, lib, r.origin, r.direction);
  EXPECT_EQ(h.pick_id, 7);
  // the eye is at (-3, 0, 0.1) and the ray aims at the box centre (0, -0.5, 0.1):
  // it meets the near face x = -0.1 after 2.9 of its 3 units along x, so the
  // distance is 2.9 * |(3, -0.5)| / 3
  EXPECT_NEAR(h.point.x(), -0.1, 1e-6);
  EXPECT_NEAR(h.distance, 2.9 * std::sqrt(9.25) / 3, 1e-4);
  EXPECT_TRUE(h.normal.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-6));

  r = cam.rayThroughPixel(px_sphere.x(), px_sphere.y(), 640, 480);
  h = PickRay(list, lib, r.origin, r.direction);
  EXPECT_EQ(h.pick_id, 9);
  // aimed at the centre: the distance to it minus the radius (tessellated sphere)
  EXPECT_NEAR(h.distance, std::sqrt(9.25) - 0.1, 2e-3);

  r = cam.rayThroughPixel(320, 10, 640, 480);  // above everything
  EXPECT_EQ(PickRay(list, lib, r.origin, r.direction).pick_id, -1);
}

TEST(PickingTest, NonPickableItemsAreIgnoredAndNearestWins) {
  MeshLibrary lib;
  int box = lib.add(MakeBox({1, 1, 1}));
  DrawList list;
  DrawItem front, back;
  front.mesh = back.mesh = box;
  front.model.block<3, 1>(0, 3) = Eigen::Vector3f(0, 0, 0);
  back.model.block<3, 1>(0, 3) = Eigen::Vector3f(3, 0, 0);
  front.pick_id = 1;
  back.pick_id = 2;
  list.items = {back, front};
  PickHit h = PickRay(list, lib, {-5, 0, 0}, {1, 0, 0});
  EXPECT_EQ(h.pick_id, 1);
  EXPECT_NEAR(h.distance, 4.5, 1e-9);
  list.items[1].pick_id = -1;
  EXPECT_EQ(PickRay(list, lib, {-5, 0, 0}, {1, 0, 0}).pick_id, 2);
}

}  // namespace
}  // namespace tb
