// teachbench's models and PyTorch (Debian's python3-torch) both ways: state dicts
// teachbench writes load into python/teachbench_models.py's modules and give the
// same outputs to 1e-6; state dicts and scripted actors made in PyTorch load here;
// a scripted actor fine-tuned here runs in Python's torch.jit.load. Skipped with a
// message where no python3 with torch was found at configure time.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/learning/model_files.h"
#include "engine/learning/ppo.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

#define TB_SKIP_WITHOUT_PYTHON_TORCH()                                                          \
  do {                                                                                          \
    TB_SKIP_WITHOUT_TORCH();                                                                    \
    if (std::string(TB_PYTHON3_TORCH).empty())                                                  \
      GTEST_SKIP() << "no python3 with torch found at configure time (apt-get install "         \
                      "python3-torch, then re-run cmake)";                                      \
  } while (0)

// Runs `script` with python/ on the path; fails the test with its output if it fails.
void RunPython(const TempDir& dir, const std::string& script) {
  WriteFileAtomic(dir / "script.py", script);
  const std::string cmd = "cd '" + dir.path() + "' && PYTHONPATH='" + std::string(TB_SOURCE_DIR) +
                          "/python' '" + TB_PYTHON3_TORCH + "' script.py > python.log 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_EQ(rc, 0) << "python failed:\n" << ReadFile(dir / "python.log");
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
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
  return m;
}

// Python helpers shared by the scripts: CSV matrices in and out (exact float32s).
const char* kPythonPrelude = R"(
import json, torch
import teachbench_models as tb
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

void ExpectNear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what;
}

TEST(PythonInterop, TeachbenchModelsLoadInPyTorch) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  GaussianPolicySpec ps;
  ps.state_dim = 5;
  ps.action_dim = 5;
  ps.initial_log_std = -0.7;
  const GaussianPolicy policy(ps, 11);
  VaeSpec vs;
  vs.input_dim = 10;
  vs.latent_dim = 5;
  const Vae vae(vs, 12);
  const Mlp mlp(MlpSpec::Make(3, {16}, 2, Activation::kRelu, Activation::kTanh), 13);
  SaveModel(dir / "policy", policy);
  SaveModel(dir / "vae", vae);
  SaveModel(dir / "mlp", mlp);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(8, 5) * 2.0, x10 = Eigen::MatrixXd::Random(8, 10);
  const Eigen::MatrixXd x3 = Eigen::MatrixXd::Random(8, 3), a = Eigen::MatrixXd::Random(8, 5);
  WriteMatrix(dir / "s.csv", s);
  WriteMatrix(dir / "a.csv", a);
  WriteMatrix(dir / "x10.csv", x10);
  WriteMatrix(dir / "x3.csv", x3);
  RunPython(dir, std::string(kPythonPrelude) + R"(
policy, vae, mlp = tm.load('policy'), tb.load('vae'), tb.load('mlp')
assert isinstance(policy, tb.GaussianPolicy) and isinstance(vae, tb.Vae)
s, a, x10, x3 = read('s.csv'), read('a.csv'), read('x10.csv'), read('x3.csv')
with torch.no_grad():
    write('act.csv', policy(s)); write('value.csv', policy.value(s)); write('logp.csv', policy.log_prob(s, a))
    write('encode.csv', vae.encode(x10)); write('recon.csv', vae(x10)); write('mlp.csv', mlp(x3))
)");
  ExpectNear(ReadMatrix(dir / "act.csv"), policy.actBatch(s), 1e-6, "policy actions");
  ExpectNear(ReadMatrix(dir / "value.csv"), policy.valueBatch(s), 1e-6, "policy values");
  ExpectNear(ReadMatrix(dir / "logp.csv"), policy.logProbBatch(s, a), 1e-5, "log-probabilities (magnitude ~10)");
  ExpectNear(ReadMatrix(dir / "encode.csv"), vae.encode(x10), 1e-6, "VAE latent means");
  ExpectNear(ReadMatrix(dir / "recon.csv"), vae.reconstruct(x10), 1e-6, "VAE reconstructions");
  ExpectNear(ReadMatrix(dir / "mlp.csv"), mlp.forward(x3), 1e-6, "MLP outputs");
}

TEST(PythonInterop, DdpgAgentLoadsInPyTorch) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  DdpgSpec spec;  // AMI's action {alpha, w'} in a safe box, state {F_m(i), i / N}
  spec.state_dim = 2;
  spec.action_low = {0.5, 0.03};
  spec.action_high = {1.5, 0.4};
  DdpgAgent agent(spec, DdpgOptions{}, 21);
  for (int i = 0; i < 64; ++i)  // a few updates so that targets differ from the nets
    agent.observe(Eigen::Vector2d(0.1 * i, 0.01 * i), Eigen::Vector2d(1.0, 0.1), -0.1 * i, Eigen::Vector2d(0.1 * i + 0.1, 0.01 * i), false);
  for (int i = 0; i < 5; ++i) agent.update();
  SaveModel(dir / "ddpg", agent);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(8, 2), a = agent.actBatch(Eigen::MatrixXd::Random(8, 2));
  WriteMatrix(dir / "s.csv", s);
  WriteMatrix(dir / "a.csv", a);
  RunPython(dir, std::string(kPythonPrelude) + R"(
ddpg = tb.load('ddpg')
s, a = read('s.csv'), read('a.csv')
with torch.no_grad():
    write('act.csv', ddpg.act(s)); write('q.csv', ddpg.q(s, a))
)");
  ExpectNear(ReadMatrix(dir / "act.csv"), agent.actBatch(s), 1e-6, "DDPG actions");
  Eigen::VectorXd q(8);
  for (int i = 0; i < 8; ++i) q[i] = agent.q(s.row(i).transpose(), a.row(i).transpose());
  ExpectNear(ReadMatrix(dir / "q.csv"), q, 1e-6, "DDPG Q values");
  const DdpgAgent loaded = LoadDdpgAgent(dir / "ddpg");
  EXPECT_EQ(loaded.actBatch(s), agent.actBatch(s));
}

// The Eigen generation against PyTorch's nn.GRU on the same weights: the multi-joint AMI paper's
// 5 GRU + 5 dense layers, 180 samples (3 cycles of 60).
TEST(PythonInterop, GruGenerationEqualsPyTorchsGru) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  GruSpec spec;
  spec.input_dim = 6;
  spec.output_dim = 4;
  const GruRegressor gru(spec, 31);
  SaveModel(dir / "gru", gru);
  const Eigen::VectorXd input = Eigen::VectorXd::Random(6);
  WriteMatrix(dir / "input.csv", input.transpose());
  RunPython(dir, std::string(kPythonPrelude) + R"(
gru = tb.load('gru')
with torch.no_grad():
    write('out.csv', gru(read('input.csv'), 180)[0])
)");
  ExpectNear(ReadMatrix(dir / "out.csv"), gru.generate(input, 180), 1e-6, "GRU outputs over 180 steps");
  EXPECT_EQ(LoadGruRegressor(dir / "gru").generate(input, 180), gru.generate(input, 180));
}

TEST(PythonInterop, PyTorchModelsLoadInTeachbench) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(8, 5), x10 = Eigen::MatrixXd::Random(8, 10);
  WriteMatrix(dir / "s.csv", s);
  WriteMatrix(dir / "x10.csv", x10);
  RunPython(dir, std::string(kPythonPrelude) + R"(
torch.manual_seed(3)
policy, vae = tm.mapping_policy(), tm.nao_vae()
with torch.no_grad():
    policy.log_std.fill_(-0.4)
tb.save('policy', policy); tb.save('vae', vae)
with torch.no_grad():
    write('act.csv', policy(read('s.csv'))); write('recon.csv', vae(read('x10.csv')))
)");
  const GaussianPolicy policy = LoadGaussianPolicy(dir / "policy");
  const Vae vae = LoadVae(dir / "vae");
  EXPECT_EQ(policy.spec().hidden, (std::vector<int>{64, 64}));
  EXPECT_NEAR(policy.logStd()[2], -0.4, 1e-7);
  ExpectNear(ReadMatrix(dir / "act.csv"), policy.actBatch(s), 1e-6, "policy actions");
  ExpectNear(ReadMatrix(dir / "recon.csv"), vae.reconstruct(x10), 1e-6, "VAE reconstructions");
}

// Python scripts the 2x64 actor; teachbench imports it, fine-tunes the policy with
// PPO (phase-3 settings), writes the actor back into the module and saves it; Python
// runs the saved TorchScript and gets teachbench's actions.
TEST(PythonInterop, ScriptedActorIsFineTunedAndHandedBack) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(16, 5);
  WriteMatrix(dir / "s.csv", s);
  RunPython(dir, std::string(kPythonPrelude) + R"(
torch.manual_seed(5)
actor = torch.jit.script(tm.mapping_policy().actor)
actor.save('actor_script.pt')
with torch.no_grad():
    write('before.csv', actor(read('s.csv')))
)");
  TorchScriptModule module = TorchScriptModule::Load(dir / "actor_script.pt");
  GaussianPolicySpec ps;
  ps.state_dim = 5;
  ps.action_dim = 5;
  GaussianPolicy policy(ps, 99);
  ImportTorchScriptActor(module, policy, dir / "actor_script.pt");
  const Eigen::MatrixXd before = ReadMatrix(dir / "before.csv");
  ExpectNear(before, policy.actBatch(s), 1e-6, "imported actor");
  ExpectNear(before, module.forward(s), 1e-6, "the module run here");

  PpoOptions o;  // TeachMe phase 3
  o.lr = 1e-3;
  o.epochs = 2;
  PpoTrainer trainer(policy, o, 7);
  for (int update = 0; update < 5; ++update)
    trainer.sampleAndUpdate(s, [](const Eigen::MatrixXd& actions, const std::vector<int>&) {
      return Eigen::VectorXd((-2.0 * (actions.array() - 0.5).matrix().rowwise().norm().array()).exp());
    }, 4);
  const Eigen::MatrixXd tuned = trainer.policy().actBatch(s);
  EXPECT_GT((tuned - before).cwiseAbs().maxCoeff(), 1e-3) << "fine-tuning should move the actor";
  ExportTorchScriptActor(trainer.policy(), module);
  module.save(dir / "tuned_script.pt");
  RunPython(dir, std::string(kPythonPrelude) + R"(
tuned = torch.jit.load('tuned_script.pt')
with torch.no_grad():
    write('after.csv', tuned(read('s.csv')))
)");
  ExpectNear(ReadMatrix(dir / "after.csv"), tuned, 1e-6, "fine-tuned TorchScript in Python");
}

// A whole scripted GaussianPolicy (actor, critic, log_std) imports everything.
TEST(PythonInterop, ScriptedWholePolicyImportsEverything) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  const Eigen::MatrixXd s = Eigen::MatrixXd::Random(6, 5);
  WriteMatrix(dir / "s.csv", s);
  RunPython(dir, std::string(kPythonPrelude) + R"(
torch.manual_seed(8)
policy = tm.mapping_policy()
with torch.no_grad():
    policy.log_std.fill_(-0.3)
torch.jit.script(policy).save('policy_script.pt')
with torch.no_grad():
    write('act.csv', policy(read('s.csv'))); write('value.csv', policy.value(read('s.csv')))
)");
  TorchScriptModule module = TorchScriptModule::Load(dir / "policy_script.pt");
  GaussianPolicySpec ps;
  ps.state_dim = 5;
  ps.action_dim = 5;
  GaussianPolicy policy(ps, 1);
  ImportTorchScriptActor(module, policy, "policy_script.pt");
  ExpectNear(ReadMatrix(dir / "act.csv"), policy.actBatch(s), 1e-6, "actions");
  ExpectNear(ReadMatrix(dir / "value.csv"), policy.valueBatch(s), 1e-6, "values");
  EXPECT_NEAR(policy.logStd()[4], -0.3, 1e-7);
  // Back: every parameter goes into the module.
  GaussianPolicy other(ps, 2);
  ExportTorchScriptActor(other, module);
  ExpectNear(module.forward(s), other.actBatch(s), 1e-6, "exported actor");
  GaussianPolicy again(ps, 3);
  ImportTorchScriptActor(module, again, "module");
  EXPECT_EQ(again.valueBatch(s), other.valueBatch(s));
}

TEST(PythonInterop, AnOrderedDictStateDictGetsAHint) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  RunPython(dir, std::string(kPythonPrelude) + R"(
torch.save(tm.mapping_policy().state_dict(), 'ordered.pt')
)");
  try {
    LoadStateDict(dir / "ordered.pt");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("save dict(module.state_dict()) instead"), std::string::npos) << e.what();
  }
}

TEST(PythonInterop, ActorOfAnotherShapeIsRefused) {
  TB_SKIP_WITHOUT_PYTHON_TORCH();
  TempDir dir;
  RunPython(dir, std::string(kPythonPrelude) + R"(
torch.jit.script(tb.Mlp.make(4, [64, 64], 5, 'tanh')).save('actor4.pt')
)");
  const TorchScriptModule module = TorchScriptModule::Load(dir / "actor4.pt");
  GaussianPolicySpec ps;
  ps.state_dim = 5;
  ps.action_dim = 5;
  GaussianPolicy policy(ps, 1);
  try {
    ImportTorchScriptActor(module, policy, "actor4.pt");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(),
                 "actor4.pt: actor.layers.0.weight: expected shape [64, 5], got [64, 4] (the policy's "
                 "state_dim 5, action_dim 5)");
  }
}

}  // namespace
}  // namespace tb
