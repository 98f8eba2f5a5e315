// Kinesthetic dragging through the real GUI: synthetic mouse input on a robot link.
#include <filesystem>

#include <gtest/gtest.h>

#include "ui/headless.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

class RobotDragTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = fs::temp_directory_path() / ("tb_drag_test_" + std::to_string(::getpid()));
    Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json";
    opt.config_dir = config_.string();
    hw_ = std::make_unique<HeadlessWorkbench>(960, 640, opt);
    hw_->moveMouse(-1, -1);
  }
  void TearDown() override {
    hw_.reset();
    fs::remove_all(config_);
  }
  // Screen position (logical px) of a link's origin.
  Eigen::Vector2d LinkPixel(const std::string& link) {
    Workbench& wb = hw_->workbench();
    Simulation* sim = wb.simulation();
    int l = sim->robot(0).model.linkIndex(link);
    Eigen::Vector3d p = sim->world().linkPose(sim->robot(0).world_index, l).translation();
    double vx, vy, vw, vh;
    wb.viewRect(&vx, &vy, &vw, &vh);
    Eigen::Vector2d px;
    EXPECT_TRUE(wb.camera().project(p, vw, vh, &px));
    return px + Eigen::Vector2d(vx, vy);
  }
  fs::path config_;
  std::unique_ptr<HeadlessWorkbench> hw_;
};

TEST_F(RobotDragTest, PausedDragMovesTheGrabbedLinkWithTheCursorAndLeavesTheCameraAlone) {
  Workbench& wb = hw_->workbench();
  Simulation* sim = wb.simulation();
  sim->control().pause();
  const uint64_t steps_at_pause = sim->world().stepCount();
  // grab the forearm-ish link under its origin (the ray hits its surface)
  Eigen::Vector2d px = LinkPixel("right_l4");
  double yaw0 = wb.camera().yawDeg();
  hw_->moveMouse(px.x(), px.y());
  ASSERT_GE(wb.hoveredPick(), 0);
  PickTarget t = sim->pickTarget(wb.hoveredPick());
  ASSERT_EQ(t.robot, 0) << "cursor is not over a robot link";
  hw_->moveMouse(px.x(), px.y(), true);
  ASSERT_TRUE(sim->dragging());
  Eigen::Vector3d start = sim->dragPoint();
  for (int i = 1; i <= 10; ++i) hw_->moveMouse(px.x() + 4 * i, px.y() - 3 * i, true);
  Eigen::Vector3d target = sim->dragTarget();
  // the target moved with the cursor, in the plane facing the camera
  EXPECT_GT((target - start).norm(), 0.02);
  Eigen::Vector3d fwd = (wb.camera().target() - wb.camera().eye()).normalized();
  EXPECT_NEAR((target - start).dot(fwd), 0.0, 1e-6);
  // IK followed: the grabbed point is on the target (1 mm) without stepping
  EXPECT_LT((sim->dragPoint() - target).norm(), 2e-3);
  EXPECT_EQ(sim->world().stepCount(), steps_at_pause);
  // the spring line is drawn while dragging
  EXPECT_FALSE(wb.drawList().overlay_lines.empty());
  hw_->moveMouse(px.x() + 40, px.y() - 30, false);
  hw_->moveMouse(px.x() + 40, px.y() - 30, false);
  EXPECT_FALSE(sim->dragging());
  EXPECT_DOUBLE_EQ(wb.camera().yawDeg(), yaw0);
}

TEST_F(RobotDragTest, RunningDragPullsTheLinkThroughThePhysics) {
  Workbench& wb = hw_->workbench();
  Simulation* sim = wb.simulation();
  sim->world().setTeachMode(0, true);
  Eigen::Vector2d px = LinkPixel("right_l4");
  hw_->moveMouse(px.x(), px.y());
  hw_->moveMouse(px.x(), px.y(), true);
  ASSERT_TRUE(sim->dragging());
  Eigen::Vector3d start = sim->dragPoint();
  // hold the cursor 60 px up for a second of frames (16.7 ms each)
  for (int i = 0; i < 60; ++i) hw_->moveMouse(px.x(), px.y() - 60, true);
  Eigen::Vector3d target = sim->dragTarget();
  double before = (start - target).norm();
  double after = (sim->dragPoint() - target).norm();
  EXPECT_GT(sim->world().time(), 0.5);
  EXPECT_LT(after, 0.5 * before) << "before " << before << " after " << after;
  EXPECT_GT(sim->dragPoint().z(), start.z());
  hw_->moveMouse(px.x(), px.y() - 60, false);
  EXPECT_FALSE(sim->world().hasPerturbation());
}

}  // namespace
}  // namespace tb
