// Runs the real teachbench executable and checks exit codes and messages.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/common/exec.h"
#include "ui/image.h"

namespace {

namespace fs = std::filesystem;

using RunResult = tb::testing_util::ExecResult;

// stdout and stderr together in `out`, in order, as a user sees them
RunResult Exec(const std::string& args) {
  return tb::testing_util::Exec(std::string(TB_TEACHBENCH_EXE) + " " + args + " 2>&1");
}

std::string TempFile(const std::string& name, const std::string& contents) {
  fs::path p = fs::temp_directory_path() / ("tb_cli_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << contents;
  return p.string();
}

TEST(CliTest, VersionAndHelp) {
  RunResult v = Exec("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("teachbench 0."), std::string::npos);
  RunResult h = Exec("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("render"), std::string::npos);
}

// Start-up maps only what a command needs: a simulation loads neither HDF5
// (and the ~25 libraries it pulls in), nor assimp, nor libtorch; each comes
// in its module on first use (the dynamic loader's own record, LD_DEBUG=libs).
TEST(CliTest, StartsWithoutTheLazyModules) {
  const tb::testing_util::ExecResult sim =
      tb::testing_util::Exec("LD_DEBUG=libs " + std::string(TB_TEACHBENCH_EXE) + " sim bed_bathing --seconds 0.01 2>&1");
  ASSERT_EQ(sim.code, 0) << sim.out;
  EXPECT_NE(sim.out.find("libode.so"), std::string::npos) << "LD_DEBUG=libs printed nothing";
  for (const char* lib : {"libhdf5", "libcurl", "libassimp", "libtorch", "libtb_recording_hdf5", "libtb_model_assimp"})
    EXPECT_EQ(sim.out.find(lib), std::string::npos) << lib << " was loaded";
}

TEST(CliTest, MissingSceneFileIsExit2NamingTheFile) {
  RunResult r = Exec("render /no/such/scene.json --out /tmp/x.png");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("/no/such/scene.json"), std::string::npos) << r.out;
}

TEST(CliTest, BadSceneFileIsExit2NamingFileAndKey) {
  std::string p = TempFile("bad.json", R"({"version": 1, "objects": [{"shape": "box", "size": [1, "x", 2]}]})");
  RunResult r = Exec("render " + p + " --out /tmp/x.png");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(p), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("objects[0].size"), std::string::npos) << r.out;
  std::string q = TempFile("broken.json", "{\"version\": 1,\n \"objects\": [\n");
  r = Exec("render " + q + " --out /tmp/x.png");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("invalid JSON"), std::string::npos) << r.out;
  fs::remove(p);
  fs::remove(q);
}

// Found by hostile-input testing: 1e999 was an internal error with nlohmann's text and no file named
TEST(CliTest, NumbersOutOfRangeInJsonAreExit2NamingFileLineAndKey) {
  std::string p = TempFile("huge.json", "{\"version\": 1,\n \"objects\": [{\"shape\": \"box\", \"mass\": 1e999}]}");
  RunResult r = Exec("sim " + p);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(p + ": line 2, column 39: objects[0].mass: the number 1e999 is out of range"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("json.exception"), std::string::npos) << r.out;
  fs::remove(p);
}

// Found by hostile-input testing: a diverging scene printed its message on stdout, stderr empty,
// no file named, exit 1 (as for an internal error)
TEST(CliTest, ADivergingSceneIsExit2NamingTheSceneAndTheBodyOnStderr) {
  // a 1 mg plate under two tonnes: the contact forces blow the plate away
  std::string p = TempFile("diverging.json", R"({"version": 1, "name": "div", "objects": [
    {"name": "feather", "shape": "box", "size": [0.5, 0.5, 0.01], "dynamic": true, "mass": 1e-6, "position": [0, 0, 0.005]},
    {"name": "anvil", "shape": "box", "size": [0.4, 0.4, 0.4], "dynamic": true, "mass": 1e6, "position": [0, 0, 0.21]},
    {"name": "anvil2", "shape": "box", "size": [0.4, 0.4, 0.4], "dynamic": true, "mass": 1e6, "position": [0.05, 0, 0.62]}]})");
  tb::testing_util::ExecResult r = tb::testing_util::Exec(std::string(TB_TEACHBENCH_EXE) + " sim " + p + " --seconds 2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("teachbench: error: " + p + ": body 'feather': linear speed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("steps"), std::string::npos) << r.out;  // the report still goes to stdout
  fs::remove(p);
}

TEST(CliTest, BadSizeIsExit2) {
  std::string scene = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  RunResult r = Exec("render " + scene + " --out /tmp/x.png --width 0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--width"), std::string::npos) << r.out;
  r = Exec("render " + scene + " --out /tmp/x.png --height abc");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--height"), std::string::npos) << r.out;
  r = Exec("render " + scene + " --out /tmp/x.png --camera 1,2");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--camera"), std::string::npos) << r.out;
}

TEST(CliTest, UnknownOptionIsExit2) {
  RunResult r = Exec("--bogus");
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(CliTest, RenderWritesAPngOfTheRequestedSize) {
  std::string scene = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  fs::path out = fs::temp_directory_path() / ("tb_cli_render_" + std::to_string(::getpid()) + ".png");
  RunResult r = Exec("render " + scene + " --out " + out.string() + " --width 200 --height 100 --camera iso");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_TRUE(fs::exists(out));
  // PNG signature and IHDR width/height (big endian at bytes 16..23)
  std::ifstream f(out, std::ios::binary);
  unsigned char h[24];
  f.read(reinterpret_cast<char*>(h), 24);
  EXPECT_EQ(h[1], 'P');
  EXPECT_EQ((h[16] << 24) | (h[17] << 16) | (h[18] << 8) | h[19], 200);
  EXPECT_EQ((h[20] << 24) | (h[21] << 16) | (h[22] << 8) | h[23], 100);
  fs::remove(out);
}

// Found by hostile-input testing: render replaced an existing PNG, wrote a blank one for a NaN
// camera, and a file in the --out path was an internal error (exit 1)
TEST(CliTest, RenderRefusesExistingOutputsNonFiniteCamerasAndFilesAsFolders) {
  std::string scene = std::string(TB_TEST_DATA_DIR) + "/golden_scene.json";
  fs::path dir = fs::temp_directory_path() / ("tb_cli_render_out_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string png = (dir / "a.png").string();
  const std::string args = " --width 64 --height 48 --out ";
  ASSERT_EQ(Exec("render " + scene + args + png).code, 0);
  const auto before = fs::last_write_time(png);
  RunResult r = Exec("render " + scene + args + png);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(png + ": exists; pass --overwrite"), std::string::npos) << r.out;
  EXPECT_EQ(fs::last_write_time(png), before);
  EXPECT_EQ(Exec("render " + scene + args + png + " --overwrite").code, 0);
  for (const char* cam : {"nan,0,1", "0,inf,1", "0,0,1e308", "0,0,1,nan,0,0"}) {
    r = Exec("render " + scene + args + (dir / "b.png").string() + " --camera " + cam);
    EXPECT_EQ(r.code, 2) << cam << ": " << r.out;
    EXPECT_NE(r.out.find("--camera"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(dir / "b.png"));
  r = Exec("render " + scene + args + png + "/c.png");  // a.png is a file
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is a file, not a folder"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// TeachMe: the calibrated skeleton of a chosen frame beside the NAO. The
// skeleton is drawn at the robot's right (-y of its torso, the image's left
// from the scene camera): the left half of the image changes, white bone lines
// and the coloured L_p2 segments appear; the robot's half barely changes.
TEST(CliTest, RenderShowsAChosenSkeletonFrameBesideTheRobot) {
  fs::path dir = fs::temp_directory_path() / ("tb_cli_skeleton_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string clip = std::string(TB_SOURCE_DIR) + "/assets/skeletons/waving_s01.skeleton";
  const std::string args = " --width 320 --height 200 --out ";
  ASSERT_EQ(Exec("render nao_teaching" + args + (dir / "plain.png").string()).code, 0);
  RunResult r = Exec("render nao_teaching --skeleton " + clip + " --frame 30" + args + (dir / "skel.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const tb::Image a = tb::ReadPng((dir / "plain.png").string()), b = tb::ReadPng((dir / "skel.png").string());
  int changed_left = 0, changed_right = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const size_t i = (size_t(y) * a.width + x) * 4;
      int d = 0;
      for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgba[i + c]) - int(b.rgba[i + c])));
      if (d > 40) ++(x < a.width * 2 / 5 ? changed_left : changed_right);
    }
  EXPECT_GT(changed_left, 150);  // ~24 bones, a pixel or two wide
  EXPECT_LT(changed_right, changed_left / 4);
  r = Exec("render nao_teaching --skeleton " + clip + " --frame 100000" + args + (dir / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(clip + ": frame 100000: not a kept frame"), std::string::npos) << r.out;
  r = Exec("render nao_teaching --frame 3" + args + (dir / "x.png").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--frame: needs --skeleton"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(CliTest, HeadlessModeRendersTheDefaultSceneAndPrintsThePath) {
  fs::path out = fs::temp_directory_path() / ("tb_cli_headless_" + std::to_string(::getpid()) + ".png");
  RunResult r = Exec("--headless --out " + out.string() + " --width 640 --height 400");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(out.string()), std::string::npos);
  EXPECT_TRUE(fs::exists(out));
  fs::remove(out);
}

}  // namespace

namespace {

TEST(CliTest, InspectPrintsJointsAndLinkPoses) {
  RunResult r = Exec("inspect " + std::string(TB_ASSETS_DIR) + "/robots/sawyer/sawyer_arm.urdf --q '{\"right_j0\": 0.5}'");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"robot\""), std::string::npos);
  EXPECT_NE(r.out.find("right_j6"), std::string::npos);
  EXPECT_NE(r.out.find("\"quaternion\""), std::string::npos);
}

TEST(CliTest, BrokenUrdfMissingMeshUnknownJointAreExit2) {
  std::string bad_xml = TempFile("bad.urdf", "<robot name='x'><link name='a'></robot>");
  RunResult r = Exec("inspect " + bad_xml);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(bad_xml), std::string::npos) << r.out;
  std::string no_mesh = TempFile("nomesh.urdf",
                                 "<robot name='x'><link name='a'><visual><geometry><mesh filename='missing.stl'/>"
                                 "</geometry></visual></link></robot>");
  r = Exec("inspect " + no_mesh);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("missing.stl"), std::string::npos) << r.out;
  std::string bad_pkg = TempFile("pkg.urdf",
                                 "<robot name='x'><link name='a'><visual><geometry><mesh filename='package://nope_pkg/m.stl'/>"
                                 "</geometry></visual></link></robot>");
  r = Exec("inspect " + bad_pkg);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("nope_pkg"), std::string::npos) << r.out;
  std::string floating = TempFile("float.urdf",
                                  "<robot name='x'><link name='a'/><link name='b'/><joint name='j' type='floating'>"
                                  "<parent link='a'/><child link='b'/></joint></robot>");
  r = Exec("inspect " + floating);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("'j'"), std::string::npos) << r.out;
  r = Exec("inspect " + std::string(TB_ASSETS_DIR) + "/robots/sawyer/sawyer_arm.urdf --q '{\"elbow\": 1}'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("unknown joint 'elbow'"), std::string::npos) << r.out;
  for (const auto& f : {bad_xml, no_mesh, bad_pkg, floating}) fs::remove(f);
}

TEST(CliTest, SimReportsTheSameStateHashOnEveryRun) {
  RunResult a = Exec("sim bed_bathing --seconds 1 --json");
  RunResult b = Exec("sim bed_bathing --seconds 1 --json");
  ASSERT_EQ(a.code, 0) << a.out;
  auto hash = [](const std::string& out) {
    size_t p = out.find("\"state_hash\"");
    return p == std::string::npos ? std::string() : out.substr(p, 40);
  };
  EXPECT_FALSE(hash(a.out).empty()) << a.out;
  EXPECT_EQ(hash(a.out), hash(b.out));
  EXPECT_NE(a.out.find("\"steps\": 1000"), std::string::npos) << a.out;
  RunResult bad = Exec("sim bed_bathing --seconds -1");
  EXPECT_EQ(bad.code, 2) << bad.out;
}

// Issue 24: who steps the dynamics is the user's choice and is said. A free
// body (a sponge dropped on the bed) cannot be stepped by ODE beside the arm
// in joint space: "auto" hands the whole world to ODE and says so once on
// stderr, naming the body; "joint_space" is refused with the reason (exit 2).
TEST(CliTest, TheStepperIsChosenAndSaid) {
  std::ifstream in(std::string(TB_ASSETS_DIR) + "/scenes/bed_bathing.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string objects = "\"objects\": [";
  ASSERT_NE(text.find(objects), std::string::npos);
  text.insert(text.find(objects) + objects.size(),
              R"({"name": "sponge", "shape": "box", "size": [0.1, 0.1, 0.05], "position": [0.3, 0.2, 0.9], )"
              R"("dynamic": true, "mass": 0.1},)");
  const std::string scene = TempFile("sponge_scene.json", text);
  RunResult a = Exec("sim " + scene + " --seconds 0.2 --json");
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("teachbench: note: scene 'bed_bathing': body 'sponge' is free: the whole world steps in ODE"),
            std::string::npos)
      << a.out;
  EXPECT_NE(a.out.find("\"stepper\": \"ode\""), std::string::npos) << a.out;
  RunResult j = Exec("sim " + scene + " --seconds 0.2 --stepper joint_space");
  EXPECT_EQ(j.code, 2) << j.out;
  EXPECT_NE(j.out.find("the stepper 'joint_space' cannot be honoured: body 'sponge' is free"), std::string::npos)
      << j.out;
  RunResult b = Exec("sim bed_bathing --seconds 0.2 --json");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("\"stepper\": \"joint_space\""), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("\"robots\""), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("\"qd\""), std::string::npos) << b.out;
  EXPECT_EQ(b.out.find("teachbench: note:"), std::string::npos) << b.out;
  RunResult o = Exec("sim bed_bathing --seconds 0.2 --stepper ode --json");
  ASSERT_EQ(o.code, 0) << o.out;
  EXPECT_NE(o.out.find("\"stepper\": \"ode\""), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("teachbench: note:"), std::string::npos) << "the user chose it: nothing to say";
  RunResult bad = Exec("sim bed_bathing --seconds 0.2 --stepper fast");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--stepper: unknown stepper 'fast' (expected auto, joint_space or ode)"), std::string::npos)
      << bad.out;
}

}  // namespace

// ---- hand-edited files are checked strictly -------------------------------------

namespace strict {

std::string Write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

// A demonstration CSV of two smooth columns (50 rows over 1 s).
std::string DemoCsv() {
  std::string s = "t,x,y\n";
  for (int i = 0; i < 50; ++i) {
    const double t = i / 49.0;
    s += std::to_string(t) + "," + std::to_string(t * t) + "," + std::to_string(1 - t) + "\n";
  }
  return s;
}

std::string ScriptWith(const std::string& driver_extra, const std::string& csv, const std::string& top_extra) {
  return "{\"version\": 1, \"scene\": \"bed_bathing\", \"duration_s\": 0.01,\n \"driver\": {\"type\": "
         "\"joint_trajectory\", \"robot\": \"sawyer\", \"csv\": \"" + csv + "\"" + driver_extra + "}" + top_extra + "}";
}

}  // namespace strict

// Each kind of hand-edit mistake the strict checks find, through the real
// executable: exit 2, nothing on stdout, one line on stderr naming the file,
// the place and the fix.
TEST(CliTest, HandEditedFilesAreCheckedStrictly) {
  using strict::Write;
  const fs::path dir = fs::temp_directory_path() / ("tb_cli_strict_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string assets = TB_ASSETS_DIR;
  const std::string wave = assets + "/trajectories/sawyer_wave.csv";
  struct Case {
    std::string what, args, expected;
  };
  std::vector<Case> cases;

  const std::string scene = Write(dir / "scene.json", "{\"version\": 1,\n \"camera\": {\"distnce\": 2}}");
  cases.push_back({"unknown key in a scene", "sim " + scene + " --seconds 0.001",
                   scene + ": line 2: camera.distnce: unknown key; did you mean 'distance'?"});
  const std::string dup = Write(dir / "dup.json", "{\"version\": 1, \"objects\": [{\"name\": \"cup\", \"shape\": \"box\"},\n"
                                                  " {\"name\": \"cup\", \"shape\": \"sphere\"}]}");
  cases.push_back({"duplicate object names", "sim " + dup + " --seconds 0.001",
                   dup + ": line 2: objects[1].name: duplicate object name 'cup' (objects[0] has it); give each object "
                         "its own name"});
  const std::string drv = Write(dir / "drv.json", strict::ScriptWith(", \"interpolat\": true", wave, ""));
  cases.push_back({"unknown key in a script's driver block", "replay " + drv + " --quiet --out " + (dir / "o").string(),
                   drv + ": line 2: driver.interpolat: unknown key; did you mean 'interpolate'?"});
  const std::string link = Write(dir / "link.json", strict::ScriptWith("", wave, ",\n \"links\": [\"sawyer/tool_clth\"]"));
  cases.push_back({"a link the robot does not have", "replay " + link + " --quiet --out " + (dir / "o").string(),
                   link + ": line 3: links[0]: robot 'sawyer' has no link 'tool_clth'; did you mean 'sawyer/tool_cloth'?"});
  const std::string typo_csv = Write(dir / "typo.csv", "t,right_j0,right_j1,right_j2,rigth_j3,right_j4,right_j5,right_j6\n"
                                                       "0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n");
  const std::string joint = Write(dir / "joint.json", strict::ScriptWith("", typo_csv, ""));
  cases.push_back({"a joint the robot does not have", "replay " + joint + " --quiet --out " + (dir / "o").string(),
                   typo_csv + ": line 1, column 5 ('rigth_j3'): robot 'sawyer' has no joint 'rigth_j3'; did you mean "
                              "'right_j3'?"});
  const std::string ok = Write(dir / "ok.json", strict::ScriptWith("", wave, ""));
  cases.push_back({"--index -1", "replay " + ok + " --quiet --out " + (dir / "o").string() + " --index -1",
                   "--index: -1 is out of range; the scripts have 1 runs, numbered 0..0"});
  const std::string hex = Write(dir / "hex.csv", "t,x\n0,1\n0.5,0x10\n1,2\n");
  cases.push_back({"a hexadecimal number in a CSV", "dmp learn " + hex + " --out " + (dir / "hex.json").string(),
                   hex + ": line 3, column 2 ('x'): '0x10' is hexadecimal; write it in decimal (16)"});
  const std::string zones = Write(dir / "zones.json", "{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zones\": [\n"
                                                      " {\"part\": \"right_forarm\", \"center\": [0, 0, 0], \"radius_m\": 0.1}]}");
  cases.push_back({"an unknown body part in a zones file", "dmp run --zones " + zones,
                   zones + ": line 2: zones[0].part: unknown body part 'right_forarm'; did you mean 'right_forearm'?"});
  std::string rules = tb::testing_util::Exec("cat " + assets + "/ami/fuzzy_rules.json").out;
  ASSERT_NE(rules.find("\"rules\""), std::string::npos);
  rules.replace(rules.find("\"rules\""), 7, "\"rule\": [], \"rules\"");
  const std::string fuzzy = Write(dir / "fuzzy.json", rules);
  cases.push_back({"an unknown key in an AMI rule base", "ami fuzzy --cost 1 --range 1 --rules " + fuzzy,
                   ": rule: unknown key; did you mean 'rules'?"});
  fs::create_directories(dir / "models");
  const std::string manifest = Write(dir / "models/teachme.json",
                                     "{\"version\": 1, \"kind\": \"teachme_models\", \"phase\": 2, \"frames_taught\": 0,\n"
                                     " \"phase3_update\": 0, \"phase3_updates\": 0}");
  cases.push_back({"an unknown key in a model folder's teachme.json",
                   "teachme evaluate --models " + (dir / "models").string() + " --eval-frames 5",
                   manifest + ": line 2: phase3_update: unknown key; did you mean 'phase3_updates'?"});
  fs::create_directories(dir / "session");
  const std::string session = Write(dir / "session/session.json",
                                    "{\"version\": 1, \"kind\": \"teachme_teaching_session\", \"clip\": \"c.skeleton\",\n"
                                    " \"models\": \"m\", \"option\": {}}");
  cases.push_back({"an unknown key in a teaching session's manifest",
                   "teachme replay " + (dir / "session").string() + " --taught " + (dir / "t.csv").string(),
                   session + ": line 2: option: unknown key; did you mean 'options'?"});

  // a DMP file whose dimensions disagree: learn one, then edit its dims
  const std::string demo = Write(dir / "demo.csv", strict::DemoCsv());
  const std::string dmp = (dir / "dmp.json").string();
  ASSERT_EQ(Exec("dmp learn " + demo + " --out " + dmp).code, 0);
  std::string text = tb::testing_util::Exec("cat " + dmp).out;
  ASSERT_NE(text.find("\"dims\": 2"), std::string::npos);
  text.replace(text.find("\"dims\": 2"), 9, "\"dims\": 3");
  Write(dmp, text);
  cases.push_back({"a DMP file whose dims disagree with its start", "dmp rollout " + dmp + " --out " + (dir / "r.csv").string(),
                   ": dmp.forcing.dims: is 3 but start has 2 values; make them agree"});
  // a recording's meta.json with an unknown key
  ASSERT_EQ(Exec("replay " + ok + " --quiet --out " + (dir / "rec").string()).code, 0);
  const std::string meta = (dir / "rec/ok-0/meta.json").string();
  text = tb::testing_util::Exec("cat " + meta).out;
  ASSERT_NE(text.find("\"seed\""), std::string::npos);
  text.replace(text.find("\"seed\""), 6, "\"sed\": 1, \"seed\"");
  Write(meta, text);
  cases.push_back({"an unknown key in a recording's meta.json",
                   "export " + (dir / "rec/ok-0").string() + " --format json --out " + (dir / "x.json").string(),
                   meta + ": line "});

  for (const Case& c : cases) {
    SCOPED_TRACE(c.what + ": teachbench " + c.args);
    const tb::testing_util::ExecResult r = tb::testing_util::Exec(std::string(TB_TEACHBENCH_EXE) + " " + c.args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("teachbench: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
}
