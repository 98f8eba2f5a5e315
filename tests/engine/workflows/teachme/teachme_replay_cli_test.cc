// `teachbench teachme replay SESSION --out MODELS2 --taught TAUGHT.csv` through
// the real executable: a session taught live (updates on the worker thread,
// an undo, a skip) replayed headless gives the same policy, float for float;
// the exported TAUGHT.csv is what `teachme finetune` reads; bad sessions are a
// one-line error and exit 2.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/learning/backend.h"
#include "engine/model/urdf_loader.h"
#include "engine/workflows/teachme/session.h"
#include "engine/workflows/teachme/taught_frames.h"
#include "tests/common/exec.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/session_test_util.h"

namespace tb {
namespace {

using test::Exec;
using test::ExecResult;

ExecResult Teachbench(const std::string& args) { return Exec(std::string(TB_TEACHBENCH_EXE) + " " + args); }

TEST(TeachMeReplayCli, ReplayGivesTheLiveSessionsPolicyAndTheTaughtCsv) {
  if (!TorchAvailable()) GTEST_SKIP() << NoTorchMessage();
  TempDir dir;
  const RobotModel nao = LoadUrdf(NaoUrdfPath());
  SaveTeachMeModels(TeachMeModels::Fresh(11), dir / "models", false);
  WriteSessionTestClip(nao, dir / "clip.skeleton", 80);
  std::vector<NamedTensor> live;
  {
    TeachMeSessionOptions o;
    o.clip = dir / "clip.skeleton";
    o.models = dir / "models";
    o.update_every = 16;
    o.eval_frames = 20;
    auto s = TeachMeSession::Create(dir / "session", o);
    for (int f = 0; f < 50; ++f) {
      s->poll();
      if (f == 7) {
        s->skip(f, "hidden");
        continue;
      }
      s->confirm(f, SessionTestPose(f));
      if (f == 20) {
        s->undo();
        s->confirm(f, SessionTestPose(f, 1));
      }
    }
    s->wait();
    EXPECT_EQ(s->curve().size(), 4u);  // 49 taught: 3 full batches of 16
    live = s->teaching().policy().parameters();
  }
  ExecResult r = Teachbench("teachme replay " + dir / "session" + " --out " + dir / "models2" + " --taught " +
                            dir / "taught.csv --recording " + dir / "taught_rec --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames_taught"], 49);
  EXPECT_EQ(j["frames_in_updates"], 48);
  EXPECT_EQ(j["updates"], 3);
  EXPECT_EQ(j["skipped"], 1);
  const std::vector<NamedTensor> replayed = LoadTeachMeModels(dir / "models2").policy.parameters();
  ASSERT_EQ(replayed.size(), live.size());
  for (size_t i = 0; i < live.size(); ++i) EXPECT_EQ(replayed[i].values, live[i].values) << live[i].name;
  const std::vector<TaughtRow> rows = ReadTaughtCsv(dir / "taught.csv");
  ASSERT_EQ(rows.size(), 49u);
  EXPECT_EQ(rows[19].frame, 20);  // frame 7 skipped
  EXPECT_EQ(rows[19].q, SessionTestPose(20, 1));
  // the recording exports read the taught dataset: 49 rows, 121 columns
  for (const char* format : {"csv", "json", "hdf5"}) {
    r = Teachbench(std::string("export ") + dir / "taught_rec" + " --format " + format + " --out " + dir / "exported." +
                   format);
    EXPECT_EQ(r.code, 0) << format << ": " << r.err;
  }
  {
    const std::string meta = ReadFile(dir / "taught_rec/meta.json");
    EXPECT_NE(meta.find("\"teachme_taught_frames\""), std::string::npos);
    EXPECT_NE(meta.find("\"RWristYaw\""), std::string::npos);
    EXPECT_NE(meta.find("\"j25_z\""), std::string::npos);
    const CsvTable t = ReadCsv(dir / "exported.csv/taught.csv");
    ASSERT_EQ(t.data.rows(), 49);
    EXPECT_EQ(t.data(19, 1), 20.0);  // frame
    EXPECT_NEAR(t.data(19, 3 + 5 + kRWristYaw), SessionTestPose(20, 1)[kRWristYaw], 1e-9);  // x_gt
  }
  // finetune reads it
  r = Teachbench("teachme finetune --models " + dir / "models" + " --taught " + dir / "taught.csv" +
                 " --update-every 16 --eval-frames 0 --out " + dir / "models3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  // an existing --out is refused, a folder without a session is a one-line error
  r = Teachbench("teachme replay " + dir / "session" + " --out " + dir / "models2");
  EXPECT_EQ(r.code, 2);
  r = Teachbench("teachme replay " + dir / "nothing" + " --out " + dir / "m4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(dir / "nothing/session.json: no teaching session here"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tb
