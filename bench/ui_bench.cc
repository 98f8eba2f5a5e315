// Headless frame time of the full GUI shell on the default scene (llvmpipe),
// at 1280x720 and 640x480, plus a baseline: the same frame with an empty scene
// (UI only), so the 3D view's cost reads as a ratio. FrameDmpRunning is the
// GUI as a researcher uses it: every workflow tab, the DMP tab open and its
// four-motion run going, 1/30 s of physics per frame (30 FPS in real time).
#include <benchmark/benchmark.h>

#include "ui/headless.h"
#include "ui/panels/dmp_panel.h"
#include "ui/panels/panels.h"

namespace {

void RunFrames(benchmark::State& state, const std::string& scene, bool shadows = true) {
  tb::Workbench::Options opt;
  opt.scene_path = scene;
  opt.config_dir = "/tmp/tb_bench_config";
  tb::HeadlessWorkbench hw(int(state.range(0)), int(state.range(1)), opt);
  hw.workbench().renderSettings().shadows = shadows;
  hw.moveMouse(-1, -1);
  for (auto _ : state) {
    hw.moveMouse(-1, -1);
    // glFinish through a read of one pixel keeps the GPU work inside the timing
    benchmark::DoNotOptimize(hw.capture().rgba[0]);
  }
}

void BM_FrameDefaultScene(benchmark::State& state) {
  RunFrames(state, std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json");
}
void BM_FrameEmptyScene(benchmark::State& state) { RunFrames(state, ""); }
void BM_FrameDefaultSceneNoShadows(benchmark::State& state) {
  RunFrames(state, std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json", false);
}

void BM_FrameDmpRunning(benchmark::State& state) {
  tb::Workbench::Options opt;
  opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json";
  opt.config_dir = "/tmp/tb_bench_config";
  const int w = int(state.range(0)), h = int(state.range(1));
  tb::HeadlessWorkbench hw(w, h, opt);
  tb::Workbench& wb = hw.workbench();
  // the GUI's panels, in its order, keeping the DMP tab's
  auto add = [&](std::unique_ptr<tb::Panel> p) {
    if (p) wb.addPanel(std::move(p));
  };
  add(tb::MakeRobotPanel(wb));
  add(tb::MakeRecordingPanel(wb));
  std::unique_ptr<tb::Panel> dmp = tb::MakeDmpPanel(wb);
  auto* panel = static_cast<tb::DmpPanel*>(dmp.get());
  add(std::move(dmp));
  add(tb::MakeTeachPanel(wb));
  add(tb::MakeAmiPanel(wb));
  if (panel == nullptr) {
    state.SkipWithError("no DMP tab");
    return;
  }
  wb.selectTab("DMP");
  hw.moveMouse(-1, -1);
  hw.moveMouse(-1, -1);
  // scroll the side panel until the Run button is on screen, then press it
  for (int i = 0; i < 50; ++i) {
    const tb::UiRect r = panel->itemRect("run");
    if (r.valid() && r.y > 0 && r.y + r.h < h) break;
    tb::InputFrame in;
    in.mouse_x = w - 200;  // over the side panel (the right 400 px)
    in.mouse_y = h / 2.0;
    in.wheel = -3;
    hw.frame(in);
  }
  const tb::UiRect r = panel->itemRect("run");
  if (!r.valid() || r.y + r.h >= h) {
    state.SkipWithError("the DMP tab's Run button is not on screen");
    return;
  }
  hw.click(r.cx(), r.cy());
  hw.moveMouse(-1, -1);
  if (panel->executor() == nullptr) {
    state.SkipWithError("the DMP run did not start");
    return;
  }
  tb::InputFrame in;
  in.dt = 1.0 / 30.0;
  in.mouse_x = in.mouse_y = -1;
  for (auto _ : state) {
    hw.frame(in);
    benchmark::DoNotOptimize(hw.capture().rgba[0]);
  }
  state.counters["sim_s"] = wb.simulation()->world().stepCount() * wb.simulation()->world().options().timestep;
}

BENCHMARK(BM_FrameDefaultSceneNoShadows)->Args({1280, 720})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameEmptyScene)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameDefaultScene)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameDmpRunning)->Args({1280, 720})->Unit(benchmark::kMillisecond)->Iterations(150);

}  // namespace
