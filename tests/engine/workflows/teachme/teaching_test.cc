// The teaching session with the scripted teacher on a small budget: phase 3
// brings the policy closer to the teacher than phase 2 left it (the wrist yaw
// above all), updates on the worker thread give the same table and weights as
// inline ones, and batches queue while an update runs.
#include "engine/workflows/teachme/teaching.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

struct Fixture {
  std::shared_ptr<const SkeletonFrameSet> frames;
  std::shared_ptr<const TeachMeEvaluator> evaluator;
};

const Fixture& Data() {
  static const Fixture f = [] {
    Fixture x;
    x.frames = std::make_shared<const SkeletonFrameSet>(MakeTeachingFrames(TestNao(), 320));
    auto set = std::make_shared<const SkeletonFrameSet>(MakeEvaluationSet(TestNao(), 300));
    x.evaluator = std::make_shared<const TeachMeEvaluator>(TestNao(), set, SmallModels().skeleton_vae);
    return x;
  }();
  return f;
}

std::vector<TeachUpdateRow> Teach(bool async, int frames, TeachMeModels* out = nullptr) {
  TeachSessionOptions o;
  o.async = async;
  o.seed = 3;
  o.source = "test";
  TeachingSession s(SmallModels(), o, Data().evaluator);
  const ScriptedTeacher teacher(Data().frames);
  for (int i = 0; i < frames; ++i) {
    s.poll();
    s.confirm(s.latent(teacher.skeleton(i)), teacher.answer(i));
  }
  s.flush();
  if (out) *out = s.result();
  return s.updates();
}

TEST(TeachMeTeaching, TeacherFramesAreInterleavedAndDisjointFromEvaluation) {
  const SkeletonFrameSet& f = *Data().frames;
  ASSERT_EQ(f.rows(), 320);
  for (int i = 0; i + 1 < 64; i += 2) {
    EXPECT_EQ(f.motion[size_t(i)], SkeletonMotion::kWaving);
    EXPECT_EQ(f.motion[size_t(i + 1)], SkeletonMotion::kSaluting);
  }
  auto subject = [](const std::string& clip) { return std::stoi(clip.substr(clip.find("subject") + 7)); };
  for (const std::string& clip : f.clips) {
    EXPECT_GE(subject(clip), TeachMeSubjects::kTeachFirst) << clip;
    EXPECT_LT(subject(clip), TeachMeSubjects::kTeachFirst + TeachMeSubjects::kTeachCount) << clip;
  }
  for (const std::string& clip : Data().evaluator->set().clips) {
    EXPECT_GE(subject(clip), TeachMeSubjects::kEvalFirst) << clip;
    EXPECT_LT(subject(clip), TeachMeSubjects::kEvalFirst + TeachMeSubjects::kEvalCount) << clip;
  }
}

TEST(TeachMeTeaching, PhaseThreeCutsTheTeacherError) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TeachMeModels result = SmallModels();
  const std::vector<TeachUpdateRow> rows = Teach(true, 320, &result);
  ASSERT_EQ(rows.size(), 6u);  // 0, 64, ..., 320
  EXPECT_EQ(rows.front().taught, 0);
  EXPECT_EQ(rows.back().taught, 320);
  const TeachMeMetrics& p2 = rows.front().eval.all;
  const TeachMeMetrics& p3 = rows.back().eval.all;
  EXPECT_LT(p3.teacher_error_rad, 0.9 * p2.teacher_error_rad);
  EXPECT_LT(p3.wrist_yaw_error_rad, 0.8 * p2.wrist_yaw_error_rad);
  EXPECT_GT(p3.L_p3, p2.L_p3);
  std::printf("phase 2: teacher error %.4f rad, wrist %.4f; after 320 taught frames %.4f, %.4f\n",
              p2.teacher_error_rad, p2.wrist_yaw_error_rad, p3.teacher_error_rad, p3.wrist_yaw_error_rad);
  EXPECT_EQ(result.manifest.phase, 3);
  EXPECT_EQ(result.manifest.frames_taught, 320);
  EXPECT_EQ(result.manifest.phase3_updates, 5);
  EXPECT_NE(result.manifest.phase3_json.find("\"actions_per_frame\":16"), std::string::npos);
}

TEST(TeachMeTeaching, WorkerThreadUpdatesEqualInlineOnes) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TeachMeModels a = SmallModels(), b = SmallModels();
  const std::string async_table = TeachUpdatesToJson(Teach(true, 150, &a));
  const std::string inline_table = TeachUpdatesToJson(Teach(false, 150, &b));
  EXPECT_EQ(async_table, inline_table);
  const auto pa = a.policy.parameters(), pb = b.policy.parameters();
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i].values, pb[i].values) << pa[i].name;
  // 150 = 2 x 64 + a last partial batch of 22
  EXPECT_EQ(Teach(false, 150).back().stats.frames, 22);
}

TEST(TeachMeTeaching, BatchesQueueWhileAnUpdateRuns) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TeachSessionOptions o;
  o.update_every = 8;
  TeachingSession s(SmallModels(), o, nullptr);
  const ScriptedTeacher teacher(Data().frames);
  int started = 0;
  for (int i = 0; i < 40; ++i) started += s.confirm(s.latent(teacher.skeleton(i)), teacher.answer(i)) ? 1 : 0;
  EXPECT_GE(started, 1);
  EXPECT_LE(s.waitingFrames(), 40 - 8);
  s.wait();
  EXPECT_FALSE(s.updating());
  ASSERT_EQ(s.updates().size(), 6u);
  for (size_t i = 1; i < s.updates().size(); ++i) {
    EXPECT_EQ(s.updates()[i].taught, long(8 * i));
    EXPECT_EQ(s.updates()[i].stats.frames, 8);
  }
  EXPECT_EQ(s.waitingFrames(), 0);
}

}  // namespace
}  // namespace tb
