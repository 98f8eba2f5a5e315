#include "engine/core/atomic_file.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

TEST(AtomicFileTest, WritesAndReplaces) {
  auto dir = std::filesystem::temp_directory_path() / "tb_atomic_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / "a.txt").string();
  WriteFileAtomic(path, "first");
  EXPECT_EQ(ReadFile(path), "first");
  WriteFileAtomic(path, "second, longer");
  EXPECT_EQ(ReadFile(path), "second, longer");
  // no temporary files left behind
  int count = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++count; }
  EXPECT_EQ(count, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileTest, MissingFolderIsUserError) {
  try {
    WriteFileAtomic("/nonexistent_dir_tb/x.json", "x");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_tb/x.json"), std::string::npos);
  }
  EXPECT_THROW(ReadFile("/nonexistent_dir_tb/y.json"), UserError);
}

}  // namespace
}  // namespace tb
