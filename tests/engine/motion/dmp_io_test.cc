#include "engine/motion/dmp_io.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/line_of.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

using testing_util::MinJerkBumpDemo;
using testing_util::QuaternionDemo;

Trajectory PoseDemo() {
  const Trajectory xy = MinJerkBumpDemo(1.0, 0.02);
  const Trajectory q = QuaternionDemo(1.0, 0.02);
  Trajectory d{xy.times, Eigen::MatrixXd(xy.samples(), 7)};
  d.positions << xy.positions, xy.positions.col(0) * 0.5, q.positions;
  return d;
}

std::string expectUserError(const std::string& text) {
  try {
    DmpFileFromJson(text, "f.json");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string validJson() {
  DmpFile f;
  f.columns = {"a", "b"};
  f.demo_dt = 0.02;
  f.model = LearnDmp(MinJerkBumpDemo(1.0, 0.02), DmpLearnOptions{});
  return DmpFileToJson(f);
}

// Replace the first occurrence of `from` (which must exist) in `s`.
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(DmpIo, RoundTripReproducesEveryModeExactly) {
  DmpLearnOptions gauss;
  gauss.bases = 7;
  gauss.width_scale = 1.3;
  gauss.integrator = DmpIntegrator::kSemiImplicitEuler;
  DmpLearnOptions ros;
  ros.forcing = ForcingMode::kRosLinear;
  ros.K = 150.0;
  const std::string path = ::testing::TempDir() + "/dmp_io_roundtrip.json";
  DmpRolloutOptions r;
  r.dt = 0.01;
  for (const DmpLearnOptions& o : {gauss, ros}) {
    DmpFile f;
    f.columns = {"a", "b"};
    f.demo_dt = 0.02;
    f.model = LearnDmp(MinJerkBumpDemo(1.0, 0.02), o);
    SaveDmpFile(path, f);
    const DmpFile g = LoadDmpFile(path);
    EXPECT_EQ(g.columns, f.columns);
    EXPECT_EQ(g.demo_dt, 0.02);
    ASSERT_FALSE(g.isPose());
    EXPECT_EQ(g.dmp().gains().K, f.dmp().gains().K);
    EXPECT_EQ(g.dmp().gains().integrator, o.integrator);
    EXPECT_EQ(g.dmp().forcing().mode(), o.forcing);
    EXPECT_EQ(g.dmp().rollout(r).positions, f.dmp().rollout(r).positions);
    for (OrientationMode m : {OrientationMode::kQuaternion, OrientationMode::kComponents}) {
      DmpFile p;
      p.columns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
      p.model = LearnPoseDmp(PoseDemo(), o, m);
      SaveDmpFile(path, p);
      const DmpFile q = LoadDmpFile(path);
      ASSERT_TRUE(q.isPose());
      EXPECT_EQ(q.pose().orientationMode(), m);
      EXPECT_EQ(q.pose().rollout(r).positions, p.pose().rollout(r).positions);
    }
  }
}

TEST(DmpIo, FileCarriesFormatAndVersion) {
  const std::string text = validJson();
  EXPECT_NE(text.find("\"format\": \"teachbench-dmp\""), std::string::npos);
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos);
  EXPECT_NE(text.find("\"mode\": \"gaussian\""), std::string::npos);
}

TEST(DmpIo, MalformedFilesNameFileAndKey) {
  const std::string good = validJson();
  // lines counted in the text: the value's own line, or the object's for a missing key
  EXPECT_EQ(expectUserError(replaced(good, "\"version\": 1", "\"version\": 7")),
            "f.json: " + LineOf(good, "\"version\": 1") +
                ": version: this file is version 7, newer than this teachbench reads (1); "
                "update teachbench or save the file from the newer version in the older format");
  EXPECT_EQ(expectUserError(replaced(good, "\"K\":", "\"Kp\":")),
            "f.json: " + LineOf(good, "\"dmp\": {") + ": dmp.K: missing; add \"K\": <number>");
  EXPECT_EQ(expectUserError(replaced(good, "\"tau\": 1.0", "\"tau\": -1.0")),
            "f.json: " + LineOf(good, "\"tau\": 1.0") + ": dmp.tau: must be > 0, got -1");
  EXPECT_EQ(expectUserError(replaced(good, "\"mode\": \"gaussian\"", "\"mode\": \"rbf\"")),
            "f.json: " + LineOf(good, "\"mode\": \"gaussian\"") +
                ": dmp.forcing.mode: expected gaussian or ros, got 'rbf'");
  EXPECT_EQ(expectUserError(replaced(good, "\"integrator\": \"euler\"", "\"integrator\": 3")),
            "f.json: " + LineOf(good, "\"integrator\": \"euler\"") +
                ": dmp.integrator: expected a string, got number 3");
  EXPECT_EQ(expectUserError(replaced(good, "\"columns\": [\n  \"a\",", "\"columns\": [")),
            "f.json: " + LineOf(good, "\"columns\": [") + ": columns: expected 2 names, got 1");
  // drop one weight of the second dimension: weights[1] has 3 numbers, not 4.
  {
    std::string s = good;
    const size_t w = s.find("\"weights\"");
    const size_t second = s.find('[', s.find(']', w) + 1);
    const size_t comma = s.find(',', second);
    s.erase(second + 1, comma - second);
    EXPECT_EQ(expectUserError(s),
              "f.json: " + LineOf(s, "[", second) + ": dmp.forcing.weights[1]: expected 4 numbers, got 3");
  }
  EXPECT_EQ(expectUserError("{\"format\": \"teachbench-dmp\",\n \"version\": 1,,}").rfind(
                "f.json: line 2, column 15: invalid JSON", 0),
            0u);
  EXPECT_EQ(expectUserError("[1, 2]"),
            "f.json: line 1: expected a JSON object {\"format\": \"teachbench-dmp\", \"version\": 1, ...}, got "
            "array [1,2]");
  EXPECT_EQ(expectUserError("{\"format\": \"other\"}"),
            "f.json: line 1: format: expected \"teachbench-dmp\", got \"other\"; this is not a teachbench dmp file");
  EXPECT_EQ(expectUserError("{\"format\": \"teachbench-dmp\", \"version\": 1,\n \"demo_dt\": 1e999}").rfind(
                "f.json: line 2, column 13: demo_dt: the number 1e999 is out of range", 0),
            0u);
  EXPECT_THROW(LoadDmpFile(::testing::TempDir() + "/no_such_dmp.json"), UserError);
}

TEST(DmpIo, PoseFileChecksDimensions) {
  DmpFile p;
  p.columns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  p.model = LearnPoseDmp(PoseDemo(), DmpLearnOptions{}, OrientationMode::kQuaternion);
  const std::string text = DmpFileToJson(p);
  // position.start with 2 numbers.
  const size_t pos = text.find("\"position\"");
  const size_t start = text.find("\"start\"", pos);
  const size_t comma = text.find(',', start);
  std::string s = text;
  s.erase(comma, text.find(',', comma + 1) - comma);
  EXPECT_EQ(expectUserError(s), "f.json: " + LineOf(s, "\"start\"", pos) + ": position.start: expected 3 numbers, got 2");
  EXPECT_EQ(expectUserError(replaced(text, "\"orientation_mode\": \"quaternion\"",
                                     "\"orientation_mode\": \"euler\"")),
            "f.json: " + LineOf(text, "\"orientation_mode\"") +
                ": orientation_mode: expected quaternion or components, got 'euler'");
}

// The dimensions of a DMP are said four times (start, goal, the weight rows,
// forcing.dims); a hand-edited file where they disagree names both sides.
TEST(DmpIo, DimensionsThatDisagreeAreRefused) {
  const std::string good = validJson();  // 2-D: start, goal and 2 weight rows
  EXPECT_EQ(expectUserError(replaced(good, "\"dims\": 2", "\"dims\": 3")),
            "f.json: " + LineOf(good, "\"dims\": 2") +
                ": dmp.forcing.dims: is 3 but start has 2 values; make them agree (one weight row, start and goal "
                "value per dimension)");
  // a third weight row (a copy of the first)
  {
    std::string s = good;
    const size_t w = s.find("\"weights\"");
    const size_t first = s.find('[', s.find('[', w) + 1);
    const size_t end = s.find(']', first);
    s.insert(end + 1, "," + s.substr(first, end + 1 - first));
    EXPECT_EQ(expectUserError(s), "f.json: " + LineOf(s, "\"weights\"") +
                                      ": dmp.forcing.weights: has 3 arrays but start has 2 values; give one array per "
                                      "dimension");
  }
  // a goal with a third value
  {
    std::string s = good;
    const size_t g = s.find('[', s.find("\"goal\""));
    s.insert(g + 1, "0.5, ");
    EXPECT_EQ(expectUserError(s), "f.json: " + LineOf(s, "\"goal\"") +
                                      ": dmp.goal: has 3 values but start has 2 values; give both one value per "
                                      "dimension");
  }
  // a start with a third value: the goal, weights and dims now disagree with it
  {
    std::string s = good;
    const size_t st = s.find('[', s.find("\"start\""));
    s.insert(st + 1, "0.5, ");
    EXPECT_EQ(expectUserError(s), "f.json: " + LineOf(s, "\"goal\"") +
                                      ": dmp.goal: has 2 values but start has 3 values; give both one value per "
                                      "dimension");
  }
  // a quaternion DMP's forcing is 3-D (angular), whatever dims says
  DmpFile p;
  p.columns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  p.model = LearnPoseDmp(PoseDemo(), DmpLearnOptions{}, OrientationMode::kQuaternion);
  const std::string pose = DmpFileToJson(p);
  const size_t o = pose.find("\"orientation\": {");
  const size_t dims = pose.find("\"dims\": 3", o);
  ASSERT_NE(dims, std::string::npos);
  std::string s = pose;
  s.replace(dims, 9, "\"dims\": 4");
  EXPECT_EQ(expectUserError(s), "f.json: " + LineOf(s, "\"dims\": 4") +
                                    ": orientation.forcing.dims: is 4 but an orientation has 3 dimensions (angular); "
                                    "make them agree (one weight row, start and goal value per dimension)");
}

// An unknown key anywhere in a DMP file (a misspelt "demo_dt" at the top, a
// misspelt forcing key deep inside) is refused with the key it was meant to be.
TEST(DmpIo, UnknownKeysAnywhereAreRefused) {
  const std::string good = validJson();
  const std::string top = replaced(good, "\"demo_dt\":", "\"demo_dtt\": 1,\n \"demo_dt\":");
  EXPECT_EQ(expectUserError(top), "f.json: " + LineOf(top, "\"demo_dtt\"") +
                                      ": demo_dtt: unknown key; did you mean 'demo_dt'? known keys here: format, "
                                      "version, columns, demo_dt, type, dmp");
  const std::string deep = replaced(good, "\"centers\":", "\"widht\": 1,\n \"centers\":");
  EXPECT_EQ(expectUserError(deep), "f.json: " + LineOf(deep, "\"widht\"") +
                                       ": dmp.forcing.widht: unknown key; did you mean 'widths'? known keys here: dims, "
                                       "mode, centers, widths, weights");
}

}  // namespace
}  // namespace tb
