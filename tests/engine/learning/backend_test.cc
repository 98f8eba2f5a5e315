// Loading the libtorch module on first use (engine/learning/backend.cc). Each case
// runs in a fresh child process (a threadsafe death test re-executes this binary),
// since a process loads the module once: the load itself is what is tested.
#include "engine/learning/backend.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/learning/mlp.h"
#include "engine/learning/model_io.h"
#include "tests/common/child_process.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// This test binary links tb_learning as teachbench does.
bool TorchMapped() { return testing_util::LibraryMapped("libtorch_cpu"); }

MlpSpec SmallSpec() { return MlpSpec::Make(2, {4}, 1, Activation::kTanh); }

[[noreturn]] void Fail(int code, const std::string& why) { testing_util::ExitChild(code, why); }

// The first network constructor with TB_LEARNING_TORCH_MODULE=`module` must throw a
// UserError naming the module, the path searched and `reason`, every time.
void ExpectLoadErrorWith(const std::string& module, const std::string& reason) {
  setenv("TB_LEARNING_TORCH_MODULE", module.c_str(), 1);
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      Mlp net(SmallSpec(), 1);
      Fail(3, "the constructor did not throw");
    } catch (const UserError& e) {
      const std::string what = e.what();
      if (what.find("teachbench: cannot load the learning module libtb_learning_torch.so (searched " + module) ==
              std::string::npos ||
          what.find(reason) == std::string::npos)
        Fail(4, "unexpected message: " + what);
      if (what.find('\n') != std::string::npos) Fail(5, "not one line: " + what);
    }
  }
  try {
    LoadStateDict("model.pt");
    Fail(6, "LoadStateDict did not throw");
  } catch (const UserError&) {
  }
  std::_Exit(0);
}

class LearningBackend : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, "threadsafe"); }
};

TEST_F(LearningBackend, LibtorchIsLoadedByTheFirstNetworkNotAtStartUp) {
  TB_SKIP_WITHOUT_TORCH();
  EXPECT_EXIT(
      {
        if (TorchMapped()) Fail(1, "libtorch is mapped before any network was made");
        Mlp net(SmallSpec(), 1);
        if (!TorchMapped()) Fail(2, "libtorch is not mapped after making a network");
        if (net.forward(Eigen::MatrixXd::Zero(3, 2)).rows() != 3) Fail(3, "forward");
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

// Background jobs make the first network on a worker thread, possibly several at once.
TEST_F(LearningBackend, FirstLoadFromConcurrentWorkerThreads) {
  TB_SKIP_WITHOUT_TORCH();
  EXPECT_EXIT(
      {
        std::vector<std::vector<NamedTensor>> params(4);
        std::vector<std::thread> workers;
        for (std::size_t i = 0; i < params.size(); ++i)
          workers.emplace_back([&params, i] { params[i] = Mlp(SmallSpec(), 7).parameters(); });
        for (std::thread& t : workers) t.join();
        for (const std::vector<NamedTensor>& p : params)
          if (p.size() != 4 || p[0].values != params[0][0].values) Fail(1, "the threads' networks differ");
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST_F(LearningBackend, AMissingModuleIsAUserError) {
  TB_SKIP_WITHOUT_TORCH();
  EXPECT_EXIT(ExpectLoadErrorWith("/nonexistent/libtb_learning_torch.so", "No such file"),
              ::testing::ExitedWithCode(0), "");
}

TEST_F(LearningBackend, AFileThatIsNotASharedLibraryIsAUserError) {
  TB_SKIP_WITHOUT_TORCH();
  EXPECT_EXIT(ExpectLoadErrorWith(std::string(TB_SOURCE_DIR) + "/README.md", "invalid ELF header"),
              ::testing::ExitedWithCode(0), "");
}

TEST_F(LearningBackend, ALibraryWithoutTheEntryPointIsAUserError) {
  TB_SKIP_WITHOUT_TORCH();
  EXPECT_EXIT(ExpectLoadErrorWith("libm.so.6", "has no tb_learning_backend"), ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace tb
