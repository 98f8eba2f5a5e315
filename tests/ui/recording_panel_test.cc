#include <gtest/gtest.h>

TEST(Placeholder, recording_panel) { GTEST_SKIP() << "panel tests not written yet"; }
