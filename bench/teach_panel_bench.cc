// The Teach (TeachMe) tab headless at 1280x720 (llvmpipe) on nao_teaching,
// with a session on a 120-frame generated clip and fresh networks (an update
// costs the same with trained ones):
//   BM_TeachFrameIdle          one GUI frame, no update running (the baseline)
//   BM_TeachFrameWhileUpdating one GUI frame while a 64-frame phase-3 update
//                              (and its evaluation on 500 + 500 frames) runs
//   BM_EnterToNextFrame        TeachPanel::confirm(): journal record written
//                              and fsync'ed, the next frame's prediction, the
//                              arm set to it
//   BM_ScriptedTeacherFrame    Enter pressed through the real panel (2 GUI
//                              frames: key down, key up); frames/min = 60 s / wall time
#include <unistd.h>

#include <filesystem>
#include <memory>

#include <benchmark/benchmark.h>

#include "engine/model/urdf_loader.h"
#include "engine/skeleton/generator.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/teachme/models.h"
#include "ui/headless.h"
#include "ui/panels/teach_panel.h"

namespace {

namespace fs = std::filesystem;

struct Fixture {
  std::string root;
  std::unique_ptr<tb::HeadlessWorkbench> hw;
  tb::TeachPanel* panel = nullptr;

  explicit Fixture(int update_every) {
    root = (fs::temp_directory_path() / ("tb_teach_bench_" + std::to_string(::getpid()))).string();
    fs::remove_all(root);
    fs::create_directories(root);
    tb::SaveTeachMeModels(tb::TeachMeModels::Fresh(7), root + "/models", false);
    const tb::RobotModel nao = tb::LoadUrdf(tb::NaoUrdfPath());
    tb::SkeletonGeneratorOptions g;
    g.frames = 120;
    g.passer_by_probability = g.glitch_rate = g.empty_start_probability = 0;
    tb::WriteNtuSkeleton(root + "/clip.skeleton", tb::GenerateSkeletonClip(nao, g).clip);
    tb::Workbench::Options opt;
    opt.scene_path = std::string(TB_ASSETS_DIR) + "/scenes/nao_teaching.json";
    opt.config_dir = root + "/config";
    opt.load_fonts = false;
    hw = std::make_unique<tb::HeadlessWorkbench>(1280, 720, opt);
    auto p = std::make_unique<tb::TeachPanel>(hw->workbench());
    panel = p.get();
    hw->workbench().addPanel(std::move(p));
    hw->workbench().selectTab("Teach (TeachMe)");
    hw->moveMouse(-1, -1);
    panel->setUpdateEvery(update_every);
    panel->setEvalFrames(500);
    panel->newSession(root + "/clip.skeleton", root + "/models", root + "/session");
    hw->moveMouse(-1, -1);
  }
  ~Fixture() {
    hw.reset();
    fs::remove_all(root);
  }
  void frame() {
    hw->moveMouse(-1, -1);
    benchmark::DoNotOptimize(hw->capture().rgba[0]);  // glFinish inside the timing
  }
  void pressEnter() {
    tb::InputFrame in;
    in.mouse_x = 200;
    in.mouse_y = 300;
    in.keys_down[tb::kKeyEnter] = true;
    hw->frame(in);
    in.keys_down[tb::kKeyEnter] = false;
    hw->frame(in);
    benchmark::DoNotOptimize(hw->capture().rgba[0]);
  }
};

void BM_TeachFrameIdle(benchmark::State& state) {
  Fixture f(100000);
  for (auto _ : state) f.frame();
}

void BM_TeachFrameWhileUpdating(benchmark::State& state) {
  Fixture f(64);
  tb::TeachMeSession* s = f.panel->session();
  long running = 0, frames = 0;
  for (auto _ : state) {
    if (!s->updating()) {
      state.PauseTiming();
      // a new batch of 64: the 64th confirm starts the update
      for (int i = 0; i < 64; ++i) s->confirm(i % s->frames(), s->predict(i % s->frames()));
      state.ResumeTiming();
    }
    running += s->updating();
    ++frames;
    f.frame();
  }
  state.counters["share_with_update_running"] = double(running) / double(std::max(1L, frames));
}

void BM_EnterToNextFrame(benchmark::State& state) {
  Fixture f(100000);
  for (auto _ : state) {
    f.panel->confirm();
    if (f.panel->frame() >= f.panel->session()->frames() - 1) {
      state.PauseTiming();
      f.panel->jump(0);
      state.ResumeTiming();
    }
  }
}

void BM_ScriptedTeacherFrame(benchmark::State& state) {
  Fixture f(64);  // updates every 64 frames, as a teacher sees them
  for (auto _ : state) f.pressEnter();
}

// wall time: the update runs on another thread, and process CPU time would count it
BENCHMARK(BM_TeachFrameIdle)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_TeachFrameWhileUpdating)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_EnterToNextFrame)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_ScriptedTeacherFrame)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace
