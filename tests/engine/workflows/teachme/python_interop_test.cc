// TeachMe model folders and PyTorch (Debian's python3-torch), both ways:
// python/teachme_models.py loads a folder teachbench wrote and predicts the
// same joints to 1e-6; an actor scripted in Python (torch.jit.script) is
// imported, fine-tuned by phase 3 here, saved back as TorchScript, and
// Python's torch.jit.load runs it to teachbench's actions within 1e-6.
// Skipped with a message where no python3 with torch was found.
#include <cstdlib>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/teaching.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

#define TB_SKIP_WITHOUT_PYTHON_TORCH()                                                              \
  do {                                                                                              \
    TB_SKIP_WITHOUT_TORCH_TEACHME();                                                                \
    if (std::string(TB_PYTHON3_TORCH).empty())                                                      \
      GTEST_SKIP() << "no python3 with torch found at configure time (apt-get install python3-torch, " \
                      "then re-run cmake)";                                                         \
  } while (0)

void RunPython(const TempDir& dir, const std::string& script) {
  WriteFileAtomic(dir / "script.py", script);
  const std::string cmd = "cd '" + dir.path() + "' && PYTHONPATH='" + std::string(TB_SOURCE_DIR) + "/python' '" +
                          TB_PYTHON3_TORCH + "' script.py > python.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "python failed:\n" << ReadFile(dir / "python.log");
}

void WriteMatrix(const std::string& path, const Eigen::MatrixXd& m) {
  std::ostringstream out;
  out.precision(17);
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out << m(r, c) << (c + 1 < m.cols() ? "," : "\n");
  WriteFileAtomic(path, out.str());
}

Eigen::MatrixXd ReadMatrix(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    rows.emplace_back();
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(std::stod(cell));
  }
  Eigen::MatrixXd m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
  return m;
}

const char* kPrelude = R"(
import torch
import teachme_models as tm
torch.set_num_threads(1)
def read(path):
    with open(path) as f:
        return torch.tensor([[float(v) for v in line.split(',')] for line in f if line.strip()], dtype=torch.float32)
def write(path, t):
    t = t.detach().reshape(t.shape[0], -1)
    with open(path, 'w') as f:
        for row in t.tolist():
            f.write(','.join(repr(float(v)) for v in row) + '\n')
)";

double MaxDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  return a.rows() == b.rows() && a.cols() == b.cols() ? (a - b).cwiseAbs().maxCoeff() : 1e9;
}

TEST(TeachMePython, AModelFolderPredictsTheSameInPyTorch) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  const TeachMeModels& m = SmallModels();
  SaveTeachMeModels(m, dir / "models", false);
  const SkeletonFrameSet frames = MakeTeachingFrames(TestNao(), 12);
  WriteMatrix(dir / "x.csv", frames.features);
  RunPython(dir, std::string(kPrelude) + R"(
models = tm.load_folder('models')
assert models.manifest['phase'] == 2 and models.manifest['version'] == 1
x = read('x.csv')
with torch.no_grad():
    write('z.csv', models.encode(x)); write('q.csv', models.predict(x))
)");
  EXPECT_LE(MaxDiff(ReadMatrix(dir / "z.csv"), m.encodeSkeletons(frames.features)), 1e-6);
  EXPECT_LE(MaxDiff(ReadMatrix(dir / "q.csv"), m.predict(frames.features)), 1e-6);
}

TEST(TeachMePython, AScriptedActorIsFineTunedInPhase3AndRunsInPython) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  RunPython(dir, std::string(kPrelude) + R"(
torch.manual_seed(5)
torch.jit.script(tm.mapping_policy().actor).save('actor_script.pt')
)");
  TeachMeModels m = SmallModels();
  ImportPolicyScript(m, dir / "actor_script.pt");
  const Eigen::MatrixXd z = Eigen::MatrixXd::Random(16, 5);
  const Eigen::MatrixXd imported = m.policy.actBatch(z);
  EXPECT_NE(imported, SmallModels().policy.actBatch(z)) << "the actor should be Python's";

  // phase 3: two updates of 32 scripted-teacher frames
  const SkeletonFrameSet frames = MakeTeachingFrames(TestNao(), 64);
  TeachSessionOptions o;
  o.update_every = 32;
  o.async = false;
  TeachingSession session(m, o, nullptr);
  for (int i = 0; i < frames.rows(); ++i)
    session.confirm(session.latent(frames.calibrated[size_t(i)]), frames.teacher.row(i).transpose());
  session.flush();
  const TeachMeModels tuned = session.result();
  EXPECT_GT((tuned.policy.actBatch(z) - imported).cwiseAbs().maxCoeff(), 1e-4) << "phase 3 should move the actor";
  SaveTeachMeModels(tuned, dir / "tuned", false);
  WriteMatrix(dir / "z.csv", z);
  RunPython(dir, std::string(kPrelude) + R"(
actor = torch.jit.load('tuned/policy_script.pt')
with torch.no_grad():
    write('a.csv', actor(read('z.csv')))
models = tm.load_folder('tuned')
assert models.manifest['policy_script'] == 'policy_script.pt' and models.manifest['phase'] == 3
with torch.no_grad():
    write('a2.csv', models.policy(read('z.csv')))
)");
  EXPECT_LE(MaxDiff(ReadMatrix(dir / "a.csv"), tuned.policy.actBatch(z)), 1e-6);
  EXPECT_LE(MaxDiff(ReadMatrix(dir / "a2.csv"), tuned.policy.actBatch(z)), 1e-6);
  // and back here: the folder's script is the tuned actor
  const TeachMeModels back = LoadTeachMeModels(dir / "tuned");
  ASSERT_TRUE(back.policy_script);
  EXPECT_LE(MaxDiff(back.policy_script->forward(z), tuned.policy.actBatch(z)), 1e-6);
}

}  // namespace
}  // namespace tb
