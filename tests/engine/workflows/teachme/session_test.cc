// Teaching sessions as folders (engine/workflows/teachme/session.h): undo,
// skip and jump keep the journal consistent; a replay of the journal gives
// the live session's policy bit for bit; a child process SIGKILLed while
// teaching or during an update loses no confirmed frame, and the resumed
// session's policy equals one that was never killed.
#include "engine/workflows/teachme/session.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/learning/model_files.h"
#include "engine/workflows/teachme/taught_frames.h"
#include "tests/common/line_of.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/session_test_util.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

extern char** environ;

namespace tb {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

// A model folder (fresh networks: phase 3 needs no pretrained policy to move)
// and a clip, made once for the program.
class TeachMeSessionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = (fs::temp_directory_path() / ("tb_session_fixture_" + std::to_string(::getpid()))).string();
    fs::remove_all(root_);
    fs::create_directories(root_);
    if (!TorchAvailable()) return;
    SaveTeachMeModels(TeachMeModels::Fresh(7), models(), false);
    WriteSessionTestClip(TestNao(), clip());
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void SetUp() override { TB_SKIP_WITHOUT_TORCH_TEACHME(); }
  static std::string models() { return root_ + "/models"; }
  static std::string clip() { return root_ + "/wave.skeleton"; }
  static TeachMeSessionOptions Options(int update_every) {
    TeachMeSessionOptions o;
    o.clip = clip();
    o.models = models();
    o.update_every = update_every;
    o.eval_frames = 50;
    return o;
  }
  static std::string root_;
};
std::string TeachMeSessionTest::root_;

std::vector<NamedTensor> PolicyOf(const std::string& model_dir) { return LoadTeachMeModels(model_dir).policy.parameters(); }

void ExpectSameTensors(const std::vector<NamedTensor>& a, const std::vector<NamedTensor>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].values, b[i].values) << a[i].name;  // exact, float by float
  }
}

TEST_F(TeachMeSessionTest, UndoSkipAndJumpKeepTheJournalConsistent) {
  TempDir dir;
  const std::string s_dir = dir / "session";
  {
    auto s = TeachMeSession::Create(s_dir, Options(8));
    EXPECT_EQ(s->frames(), 160);
    EXPECT_EQ(s->firstUntaught(), 0);
    for (int f = 0; f < 5; ++f) s->confirm(f, SessionTestPose(f));
    EXPECT_EQ(s->undo(), 4);  // the last confirm
    EXPECT_EQ(s->status(4), TeachFrameStatus::kUntaught);
    s->skip(4, "arm hidden");
    s->confirm(10, SessionTestPose(10));     // a jump ahead
    s->confirm(2, SessionTestPose(2, 1));    // frame 2 taught again
    EXPECT_EQ(s->firstUntaught(), 5);
    EXPECT_EQ(s->teaching().taught(), 6);
    // a pose outside the limits is journalled as the robot can show it
    Eigen::VectorXd wild = SessionTestPose(5);
    wild[kLShoulderPitch] = 9.0;
    s->confirm(5, wild);
    EXPECT_EQ((*s->taughtPose(5))[kLShoulderPitch], 2.08567);  // the URDF's upper limit
    EXPECT_EQ(s->undo(), 5);
    EXPECT_EQ(s->undo(), 2);  // back to the first pose of frame 2
    EXPECT_EQ(*s->taughtPose(2), SessionTestPose(2));
    s->confirm(2, SessionTestPose(2, 1));
    // fill the batch of 8: it closes, nothing before it can be undone
    s->confirm(6, SessionTestPose(6));
    s->confirm(7, SessionTestPose(7));
    EXPECT_EQ(s->teaching().taught(), 8);
    EXPECT_FALSE(s->canUndo());
    EXPECT_EQ(s->undo(), -1);
    s->wait();
    EXPECT_EQ(s->curve().size(), 2u);
  }
  auto s = TeachMeSession::Open(s_dir, true);
  EXPECT_TRUE(s->resumeReport().empty());
  EXPECT_EQ(s->status(4), TeachFrameStatus::kSkipped);
  EXPECT_EQ(s->skipReason(4), "arm hidden");
  EXPECT_EQ(s->status(3), TeachFrameStatus::kTaught);
  EXPECT_EQ(s->status(5), TeachFrameStatus::kUntaught);
  EXPECT_EQ(*s->taughtPose(2), SessionTestPose(2, 1));
  EXPECT_EQ(*s->taughtPose(10), SessionTestPose(10));
  EXPECT_EQ(s->firstUntaught(), 5);
  EXPECT_EQ(s->taughtCount(), 7);  // 0 1 2 3 6 7 10 (2 twice)
  EXPECT_EQ(s->teaching().taught(), 8);
  EXPECT_EQ(s->curve().size(), 2u);  // the update, replayed
  // the taught dataset as finetune reads it: the confirms in teaching order
  s->exportTaughtCsv(dir / "taught.csv");
  const std::vector<TaughtRow> rows = ReadTaughtCsv(dir / "taught.csv");
  ASSERT_EQ(rows.size(), 8u);
  const int order[] = {0, 1, 2, 3, 10, 2, 6, 7};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(rows[size_t(i)].frame, order[i]);
    if (i != 2) {
      EXPECT_EQ(rows[size_t(i)].q, *s->taughtPose(order[i]));  // 17 digits: exact
    }
  }
  EXPECT_EQ(rows[2].q, SessionTestPose(2));
  EXPECT_EQ(rows[0].clip_path, clip());
  EXPECT_NE(ErrorOf([&] { TeachMeSession::Create(s_dir, Options(8)); }).find("session.json: already exists"),
            std::string::npos);
}

TEST_F(TeachMeSessionTest, ReplayGivesTheLiveSessionsPolicyBitForBit) {
  TempDir dir;
  const std::string s_dir = dir / "session";
  std::vector<NamedTensor> live;
  double lp3_before = 0, lp3_after = 0;
  {
    auto s = TeachMeSession::Create(s_dir, Options(32));
    // as the GUI does: confirm, poll between frames, undo now and then
    for (int f = 0; f < 100; ++f) {
      s->poll();
      s->confirm(f, SessionTestPose(f));
      if (f % 13 == 5 && s->canUndo()) {
        s->undo();
        s->confirm(f, SessionTestPose(f, 2));
      }
      if (f == 20) s->skip(21, "occluded"), ++f;
    }
    s->requestUpdate();  // on demand: the last partial batch
    s->wait();
    ASSERT_GE(s->curve().size(), 4u);
    lp3_before = s->curve()[0].taught_L_p3;  // NaN: nothing taught at 0
    EXPECT_TRUE(std::isnan(lp3_before));
    live = s->teaching().policy().parameters();
    // an update brings the predictions for the taught frames closer to x_gt
    // (L_p3 = exp(-2 ||pred - x_gt||) of the frames in updates, before/after update 1)
    const TeachUpdateRow& u1 = s->teaching().updates()[1];
    lp3_before = u1.stats.mean_L_p3_before;
    lp3_after = u1.stats.mean_L_p3_after;
  }
  EXPECT_GT(lp3_after, lp3_before);
  const std::string j = ReplayTeachMeSession(s_dir, dir / "models2", false, dir / "taught.csv");
  EXPECT_NE(j.find("\"frames_taught\":99"), std::string::npos) << j;
  ExpectSameTensors(PolicyOf(dir / "models2"), live);
  // the last snapshot holds the same weights
  int last = 0;
  const TeachJournal journal(s_dir + "/journal.tbj", false);
  for (const TeachRecord& r : journal.records())
    if (r.op == TeachRecord::Op::kUpdate) last = r.update;
  ASSERT_EQ(last, 4);  // 32 + 32 + 32 + 3
  ExpectSameTensors(LoadGaussianPolicy(s_dir + "/snapshots/policy_004").parameters(), live);
  EXPECT_EQ(LoadTeachMeModels(dir / "models2").manifest.phase, 3);
  EXPECT_EQ(ReadTaughtCsv(dir / "taught.csv").size(), 99u);
}

// Runs the child (session_child.cc) and reads its lines; kills it on request.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int p[2];
    if (::pipe(p) != 0) return;
    posix_spawn_file_actions_t a;
    posix_spawn_file_actions_init(&a);
    posix_spawn_file_actions_adddup2(&a, p[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&a, p[0]);
    posix_spawn_file_actions_addclose(&a, p[1]);
    std::vector<char*> argv;
    std::string exe = TB_SESSION_CHILD_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& s : copy) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn(&pid_, exe.c_str(), &a, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&a);
    ::close(p[1]);
    out_ = ::fdopen(p[0], "r");
  }
  ~Child() {
    kill();
    if (out_) std::fclose(out_);
  }
  // The next line ("" at the end of the output).
  std::string line() {
    char buf[256];
    if (!out_ || !std::fgets(buf, sizeof buf, out_)) return "";
    return buf;
  }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    killed_ = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    pid_ = -1;
  }
  bool killed() const { return killed_; }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  bool killed_ = false;
};

// The frames 0..n-1 are taught with their poses, bit for bit.
void ExpectTaughtPrefix(const TeachMeSession& s, int n) {
  for (int f = 0; f < n; ++f) {
    ASSERT_EQ(s.status(f), TeachFrameStatus::kTaught) << "frame " << f;
    EXPECT_EQ(*s.taughtPose(f), SessionTestPose(f)) << "frame " << f;
  }
}

TEST_F(TeachMeSessionTest, KilledWhileTeachingLosesNoConfirmedFrame) {
  TempDir dir;
  const std::string s_dir = dir / "session";
  int seen = 0;
  {
    Child child({s_dir, clip(), models(), "40", "64"});
    for (std::string l = child.line(); !l.empty(); l = child.line()) {
      if (std::sscanf(l.c_str(), "confirmed %d", &seen) == 1 && seen == 25) break;
    }
    child.kill();  // at once: the child is confirming frame 26 or later
    ASSERT_TRUE(child.killed());
  }
  ASSERT_EQ(seen, 25);
  auto s = TeachMeSession::Open(s_dir);
  const int taught = s->taughtCount();
  EXPECT_GE(taught, 25);  // every confirm the child reported (it may have done more)
  ExpectTaughtPrefix(*s, taught);
  EXPECT_EQ(s->firstUntaught(), taught);
  // teaching goes on where it stopped
  s->confirm(s->firstUntaught(), SessionTestPose(taught));
  EXPECT_EQ(s->firstUntaught(), taught + 1);
}

TEST_F(TeachMeSessionTest, KilledDuringAnUpdateResumesWithTheSamePolicy) {
  TempDir dir;
  const std::string s_dir = dir / "session";
  int seen = 0, updating = 0;
  {
    Child child({s_dir, clip(), models(), "100", "16"});
    for (std::string l = child.line(); !l.empty(); l = child.line()) {
      if (std::sscanf(l.c_str(), "confirmed %d updating %d", &seen, &updating) == 2 && seen == 17) break;
    }
    child.kill();  // the update of frames 0-15 started one confirm ago
    ASSERT_TRUE(child.killed());
  }
  ASSERT_EQ(seen, 17);
  // `updating` is almost always 1 here (the update takes tens of ms, a confirm
  // a few); not asserted, as it depends on the machine's speed. Either way the
  // child never took the update: it was killed before journalling it.
  if (updating != 1) std::printf("note: the child's update had ended before the kill\n");
  int before = 0;
  {
    TeachJournal j(s_dir + "/journal.tbj", false);
    for (const TeachRecord& r : j.records()) before += r.op == TeachRecord::Op::kUpdate;
  }
  EXPECT_EQ(before, 0);  // the child never took an update
  auto s = TeachMeSession::Open(s_dir);
  const int taught = s->taughtCount();
  EXPECT_GE(taught, 17);
  ExpectTaughtPrefix(*s, taught);
  EXPECT_EQ(s->firstUntaught(), taught);
  s->wait();
  const int updates = taught / 16;
  EXPECT_EQ(int(s->curve().size()) - 1, updates);
  EXPECT_TRUE(fs::exists(s_dir + "/snapshots/policy_001.pt"));
  // a session that was never killed, taught the same frames, has the same policy
  auto ref = TeachMeSession::Create(dir / "reference", Options(16));
  for (int f = 0; f < taught; ++f) ref->confirm(f, SessionTestPose(f));
  ref->wait();
  ExpectSameTensors(s->teaching().policy().parameters(), ref->teaching().policy().parameters());
}

TEST_F(TeachMeSessionTest, TornLastRecordIsReportedNotFatal) {
  TempDir dir;
  const std::string s_dir = dir / "session";
  {
    auto s = TeachMeSession::Create(s_dir, Options(64));
    for (int f = 0; f < 3; ++f) s->confirm(f, SessionTestPose(f));
  }
  { std::ofstream(s_dir + "/journal.tbj", std::ios::app) << "1234abcd {\"seq\":4,\"op\":\"con"; }
  auto s = TeachMeSession::Open(s_dir);
  EXPECT_EQ(s->resumeReport(), s_dir + "/journal.tbj: line 5: torn last record dropped (no newline at the end)");
  EXPECT_EQ(s->firstUntaught(), 3);
  ExpectTaughtPrefix(*s, 3);
  // a well-formed record that does not fit the clip names its line
  s.reset();
  {
    TeachJournal j(s_dir + "/journal.tbj", true);
    TeachRecord r;
    r.op = TeachRecord::Op::kSkip;
    r.frame = 999;
    j.append(r);
  }
  EXPECT_EQ(ErrorOf([&] { TeachMeSession::Open(s_dir); }),
            s_dir + "/journal.tbj: line 5: frame 999 is not one of the clip's 160 kept frames (0..159)");
  // a model folder changed under the session is refused (its policy would not replay)
  fs::copy(models(), dir / "models_copy", fs::copy_options::recursive);
  {
    TeachMeSessionOptions o = Options(64);
    o.models = dir / "models_copy";
    TeachMeSession::Create(dir / "s2", o);
  }
  SaveTeachMeModels(TeachMeModels::Fresh(8), dir / "models_copy", true);
  EXPECT_NE(ErrorOf([&] { TeachMeSession::Open(dir / "s2"); })
                .find(dir / "s2/session.json: models_crc32.nao_vae.pt: " + dir / "models_copy/nao_vae.pt changed since"),
            std::string::npos)
      << ErrorOf([&] { TeachMeSession::Open(dir / "s2"); });
  // bad input is a one-line error naming the file and place
  fs::create_directories(dir / "bad");
  WriteFileAtomic(dir / "bad/session.json", "{\"version\": 9, \"kind\": \"teachme_teaching_session\"}");
  EXPECT_EQ(ErrorOf([&] { TeachMeSession::Open(dir / "bad"); }),
            dir / "bad/session.json: line 1: version: this file is version 9, newer than this teachbench reads (1); "
                  "update teachbench or save the file from the newer version in the older format");
  EXPECT_NE(ErrorOf([&] { TeachMeSession::Open(dir / "none"); }).find("no teaching session here"), std::string::npos);
}

// A "kind" that is not a string was nlohmann's type_error, which escaped as a
// crash instead of a UserError (no torch needed: the manifest alone).
TEST(TeachMeSession, ManifestOfTheWrongTypesNamesTheKey) {
  EXPECT_EQ(ErrorOf([] { TeachMeSessionManifestFromJson(R"({"version": 1, "kind": 1})", "s/session.json", "s"); }),
            "s/session.json: line 1: kind: expected \"teachme_teaching_session\", got number 1; this is not a teachme "
            "teaching session file");
  // 2^32 + 1 wrapped to 1 as an int
  EXPECT_NE(ErrorOf([] {
              TeachMeSessionManifestFromJson(R"({"version": 4294967297, "kind": "teachme_teaching_session"})",
                                             "s/session.json", "s");
            }).find("s/session.json: line 1: version: this file is version 4294967297, newer"),
            std::string::npos);
  TeachMeSessionOptions o;
  o.clip = "clip.skeleton";
  o.models = "/nonexistent/models";
  o.update_every = 4;
  const TeachMeSessionOptions back = TeachMeSessionManifestFromJson(TeachMeSessionManifestJson(o), "s/session.json", "s");
  EXPECT_EQ(back.clip, "s/clip.skeleton");
  EXPECT_EQ(back.models, "/nonexistent/models");
  EXPECT_EQ(back.update_every, 4);
}

// A hand-edited manifest: a misspelt option or top key is refused, naming the
// key it was meant to be (it would otherwise fall back to its default, and the
// session would replay to another policy).
TEST(TeachMeSession, ManifestUnknownKeysAreRefused) {
  TeachMeSessionOptions o;
  o.clip = "clip.skeleton";
  o.models = "/nonexistent/models";
  std::string text = TeachMeSessionManifestJson(o);
  const size_t at = text.find("\"update_every\"");
  ASSERT_NE(at, std::string::npos);
  std::string typo = text;
  typo.replace(at, 14, "\"update_evry\"");
  EXPECT_EQ(ErrorOf([&] { TeachMeSessionManifestFromJson(typo, "s/session.json", "s"); }),
            "s/session.json: " + LineOf(typo, "\"update_evry\"") +
                ": options.update_evry: unknown key; did you mean 'update_every'? known keys here: update_every, seed, "
                "actions_per_frame, eval_frames");
  std::string top = text;
  top.replace(top.find("\"clip\""), 6, "\"clip\": \"clip.skeleton\", \"clips\"");
  EXPECT_THAT(ErrorOf([&] { TeachMeSessionManifestFromJson(top, "s/session.json", "s"); }),
              ::testing::HasSubstr(": clips: unknown key; did you mean 'clip'?"));
}

}  // namespace
}  // namespace tb
