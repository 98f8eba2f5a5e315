// Renders a small known scene headless and compares it with a PNG checked in
// under tests/data. Regenerate on purpose with TB_UPDATE_GOLDEN=1.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/scene/simulation.h"
#include "tests/common/temp_dir.h"
#include "ui/egl_context.h"
#include "ui/headless.h"
#include "ui/image.h"
#include "ui/renderer.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

TEST(GoldenImageTest, SmallSceneMatchesCheckedInPng) {
  std::string scene = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  std::string golden = std::string(TB_TEST_DATA_DIR) + "/golden_scene.png";
  Image img = RenderScene(scene, 320, 240, "scene");
  if (std::getenv("TB_UPDATE_GOLDEN")) {
    WritePng(golden, img);
    GTEST_SKIP() << "golden image rewritten: " << golden;
  }
  Image ref = ReadPng(golden);
  // llvmpipe versions differ in rasterisation details at edges: allow small
  // per-channel noise and a few percent of edge pixels
  ImageDiff d = CompareImages(img, ref, 24);
  double fraction = double(d.differing_pixels) / (img.width * img.height);
  if (fraction > 0.01) {
    fs::create_directories(TB_TEST_OUTPUT_DIR);
    std::string actual = std::string(TB_TEST_OUTPUT_DIR) + "/golden_actual.png";
    std::string diff = std::string(TB_TEST_OUTPUT_DIR) + "/golden_diff.png";
    WritePng(actual, img);
    if (!d.visual.rgba.empty()) WritePng(diff, d.visual);
    ADD_FAILURE() << d.differing_pixels << " pixels differ (" << fraction * 100 << " %), max channel diff "
                  << d.max_channel_diff << "; actual image: " << actual << ", diff image: " << diff;
  }
}

// Independent of the golden file: the three objects' colours show up where the
// camera math says their centres project.
TEST(GoldenImageTest, ObjectsAppearWhereTheCameraProjectsThem) {
  std::string scene_path = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  Image img = RenderScene(scene_path, 320, 240, "scene");
  SceneDesc desc = LoadScene(scene_path);
  OrbitCamera cam(desc.camera);
  struct Expect { Eigen::Vector3d p; int channel; };
  std::vector<Expect> ex = {{{0, -0.35, 0.2}, 0}, {{0, 0.35, 0.2}, 1}, {{-0.45, 0.05, 0.08}, 2}};
  for (const Expect& e : ex) {
    // the centre is inside the object; move towards the eye to hit its surface pixel
    Eigen::Vector2d px;
    ASSERT_TRUE(cam.project(e.p, 320, 240, &px));
    int x = int(std::lround(px.x())), y = int(std::lround(px.y()));
    const uint8_t* c = &img.rgba[size_t(y * 320 + x) * 4];
    int dominant = 0;
    for (int k = 1; k < 3; ++k) if (c[k] > c[dominant]) dominant = k;
    EXPECT_EQ(dominant, e.channel) << "pixel (" << x << "," << y << ") = " << int(c[0]) << "," << int(c[1]) << ","
                                   << int(c[2]);
  }
  // the background above the objects is neither black nor saturated: the
  // gradient was drawn
  const uint8_t* top = &img.rgba[size_t(2 * 320 + 160) * 4];
  EXPECT_GT(int(top[2]), 20);
  EXPECT_LT(int(top[2]), 200);
}

// Renders `scene_path` at 320 x 240 with its camera: the ground point
// `shadow_pt` must be darker than `lit_pt` (summed RGB, by more than 30).
void ExpectShadowed(const std::string& scene_path, const Eigen::Vector3d& shadow_pt, const Eigen::Vector3d& lit_pt) {
  const SceneDesc desc = LoadScene(scene_path);
  const OrbitCamera cam(desc.camera);
  const Image img = RenderScene(scene_path, 320, 240, "scene");
  Eigen::Vector2d a, b;
  ASSERT_TRUE(cam.project(shadow_pt, 320, 240, &a));
  ASSERT_TRUE(cam.project(lit_pt, 320, 240, &b));
  auto lum = [&](const Eigen::Vector2d& p) {
    const uint8_t* c = &img.rgba[size_t(int(p.y()) * 320 + int(p.x())) * 4];
    return int(c[0]) + c[1] + c[2];
  };
  EXPECT_LT(lum(a) + 30, lum(b)) << "shadow pixel " << a.transpose() << " lit pixel " << b.transpose();
}

// Shadows: the ground right beside the box on the side away from the light is
// darker than ground far from everything.
TEST(GoldenImageTest, BoxCastsAShadowOnTheGround) {
  std::string scene_path = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  // light travels along (-0.5, -0.3, -1): the box (footprint x in [-0.2, 0.2],
  // y in [-0.55, -0.15], top at 0.4 m) shadows its footprint shifted by
  // h * (-0.5, -0.3) for every height h; at h = 0.4 that is x in [-0.4, 0],
  // y in [-0.67, -0.27], which contains (-0.3, -0.5) outside the box itself
  Eigen::Vector3d shadow_pt(-0.3, -0.5, 0);
  Eigen::Vector3d lit_pt(-1.0, 0.6, 0);
  ExpectShadowed(scene_path, shadow_pt, lit_pt);
}

// A scene standing high above the ground still shadows it: the light's depth
// range reaches the ground under the scene (it used to end 4 scene radii from
// the light, short of the ground for a small scene 1 m up: no shadow at all).
TEST(GoldenImageTest, ASmallSceneHighAboveTheGroundShadowsIt) {
  TempDir tmp;
  const std::string scene_path = tmp / "high.json";
  WriteFileAtomic(scene_path, R"({"version": 1, "name": "high",
    "camera": {"target": [0, 0, 0.5], "distance": 3.0, "yaw_deg": 30, "pitch_deg": 35, "fov_deg": 45},
    "light_direction": [-0.5, -0.3, -1.0],
    "objects": [{"name": "box", "shape": "box", "size": [0.3, 0.3, 0.1], "position": [0, 0, 1.2], "color": [0.85, 0.2, 0.2]}]})");
  // the box's centre along the light down to z = 0: 1.2 * (-0.5, -0.3)
  const Eigen::Vector3d shadow_pt(-0.6, -0.36, 0), lit_pt(0.6, 0.6, 0);
  ExpectShadowed(scene_path, shadow_pt, lit_pt);
}

// The renderer keeps its shadow map while the casters and the light stay
// where they were: a kept map must give the picture a fresh renderer draws,
// before and after the red box moves (a stale map would leave its shadow
// behind), with a light that moved too.
TEST(GoldenImageTest, AKeptShadowMapDrawsWhatAFreshRendererDraws) {
  Simulation sim(LoadScene(std::string(TB_TEST_DATA_DIR) + "/golden_scene.json"));
  EglContext egl;
  OffscreenTarget target(320, 240);
  OrbitCamera cam(sim.scene().desc().camera);
  RenderSettings settings;
  settings.light_direction = sim.scene().desc().light_direction;
  DrawList list;
  sim.appendDrawList(list, false);
  sim.scene().bounds(list, &settings.scene_center, &settings.scene_radius);
  auto draw = [&](Renderer& r) {
    target.bind();
    r.render(list, sim.scene().meshes(), cam, settings, 0, 0, 320, 240);
    return target.readPixels();
  };
  auto fresh = [&] {
    Renderer r;
    return draw(r);
  };
  Renderer kept;
  const std::vector<uint8_t> first = draw(kept);
  EXPECT_EQ(draw(kept), first);  // nothing moved: the kept map
  // the red box 0.5 m along +x: its shadow moves with it
  list.items[0].model(0, 3) += 0.5f;
  const std::vector<uint8_t> moved = draw(kept);
  EXPECT_NE(moved, first);
  EXPECT_EQ(moved, fresh());
  // the box slides over five frames, then stops: while it moves only it is
  // drawn into the map (the still casters' pass is kept), once it stops
  // nothing is drawn
  const Renderer::ShadowStats before = kept.shadowStats();
  int still_passes = -1;
  for (int f = 0; f < 7; ++f) {
    if (f < 5) list.items[0].model(1, 3) += 0.05f;
    EXPECT_EQ(draw(kept), fresh()) << "frame " << f;
    if (f == 1) still_passes = kept.shadowStats().still_passes;
    if (f >= 1 && f < 5) {
      EXPECT_EQ(kept.shadowStats().still_passes, still_passes) << "frame " << f;
    }
  }
  EXPECT_EQ(kept.shadowStats().map_updates - before.map_updates, 6);  // 5 moving frames and the first still one
  const Renderer::ShadowStats stopped = kept.shadowStats();
  draw(kept);
  EXPECT_EQ(kept.shadowStats().map_updates, stopped.map_updates);
  EXPECT_EQ(kept.shadowStats().still_passes, stopped.still_passes);
  // the light turns
  settings.light_direction = Eigen::Vector3d(0.4, -0.3, -1.0);
  EXPECT_EQ(draw(kept), fresh());
  // shadows off and on again
  settings.shadows = false;
  EXPECT_EQ(draw(kept), fresh());
  settings.shadows = true;
  EXPECT_EQ(draw(kept), fresh());
}

}  // namespace
}  // namespace tb
