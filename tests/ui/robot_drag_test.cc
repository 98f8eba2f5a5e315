#include <gtest/gtest.h>
TEST(RobotDragTest, Placeholder) { GTEST_SKIP(); }
