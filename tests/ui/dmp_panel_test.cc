#include <gtest/gtest.h>

TEST(Placeholder, dmp_panel) { GTEST_SKIP() << "panel tests not written yet"; }
