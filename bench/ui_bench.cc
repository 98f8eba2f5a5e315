// Headless frame time of the full GUI shell on the default scene (llvmpipe),
// at 1280x720 and 640x480, plus a baseline: the same frame with an empty scene
// (UI only), so the 3D view's cost reads as a ratio.
#include <benchmark/benchmark.h>

#include "ui/headless.h"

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
BENCHMARK(BM_FrameDefaultSceneNoShadows)->Args({1280, 720})->Unit(benchmark::kMillisecond);

BENCHMARK(BM_FrameEmptyScene)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrameDefaultScene)->Args({1280, 720})->Args({640, 480})->Unit(benchmark::kMillisecond);

}  // namespace
