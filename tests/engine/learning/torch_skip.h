// Skips a learning test with a message when tb_learning was built without libtorch.
#pragma once

#include <gtest/gtest.h>

#include "engine/learning/backend.h"

#define TB_SKIP_WITHOUT_TORCH()                                              \
  do {                                                                       \
    if (!::tb::TorchAvailable()) GTEST_SKIP() << ::tb::NoTorchMessage();     \
  } while (0)
