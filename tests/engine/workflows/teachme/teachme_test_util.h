// Shared fixtures of the TeachMe tests: the NAO model, a small pretrained model
// set (made once per test program: phases 1-2 on a scaled-down budget), and
// the python3-with-torch skip.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "engine/learning/backend.h"
#include "engine/model/urdf_loader.h"
#include "engine/workflows/teachme/phases.h"

namespace tb {

inline const RobotModel& TestNao() {
  static const RobotModel model = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf");
  return model;
}

// Phases 1-2 on a small budget (a few seconds): enough for a policy that
// imitates roughly, which is all the phase-3 tests need.
inline PretrainOptions SmallPretrainOptions(std::uint64_t seed = 1) {
  PretrainOptions o = PretrainOptionsForFrames(20480, seed);
  o.skeleton_waving_frames = 1500;
  o.skeleton_saluting_frames = 1500;
  o.nao_reference.waving_frames = 4000;
  o.nao_reference.saluting_frames = 2000;
  o.skeleton_vae.epochs = 30;
  o.nao_vae.epochs = 40;
  return o;
}

inline const TeachMeModels& SmallModels() {
  static const TeachMeModels models = Pretrain(TestNao(), SmallPretrainOptions());
  return models;
}

#define TB_SKIP_WITHOUT_TORCH_TEACHME()                                  \
  do {                                                                   \
    if (!::tb::TorchAvailable()) GTEST_SKIP() << ::tb::NoTorchMessage(); \
  } while (0)

}  // namespace tb
