#include "engine/recording/recording.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/recording/recording_writer.h"
#include "tests/common/line_of.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// A complete recording: q (2 columns) with rows (i, -i), i = 0..9, and 3 markers.
std::string MakeRecording(const TempDir& tmp, bool close = true) {
  std::string dir = tmp / "rec";
  RecordingWriter w;
  w.create(dir, RecordingInfo{});
  int q = w.addStream("q", StreamKind::kJointPositions, {"a", "b"}, {"rad", "rad"}, 10);
  w.start();
  for (int i = 0; i < 10; ++i) {
    double row[2] = {1.0 * i, -1.0 * i};
    w.append(q, row);
  }
  for (int i = 0; i < 3; ++i) w.mark(i, "m" + std::to_string(i));
  if (close) w.close();
  return dir;
}

std::string ErrorOf(const std::string& dir) {
  try {
    Recording::Open(dir);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

void Chop(const std::string& path, uintmax_t bytes) {
  fs::resize_file(path, fs::file_size(path) - bytes);
}

void Patch(const std::string& path, long offset, const void* data, size_t n) {
  FILE* f = std::fopen(path.c_str(), "r+b");
  ASSERT_NE(f, nullptr);
  std::fseek(f, offset, SEEK_SET);
  std::fwrite(data, 1, n, f);
  std::fclose(f);
}

void ReplaceInMeta(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = ReadFile(dir + "/meta.json");
  size_t p = text.find(from);
  ASSERT_NE(p, std::string::npos) << from;
  text.replace(p, from.size(), to);
  WriteFileAtomic(dir + "/meta.json", text);
}

TEST(RecordingTest, TruncatedLastRowIsDroppedAndReported) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp);
  Chop(dir + "/q.bin", 5);  // the last 16-byte row loses 5 bytes
  Recording r = Recording::Open(dir);
  EXPECT_TRUE(r.truncated());
  EXPECT_NE(r.truncationMessage().find(dir + "/q.bin: last row cut off (11 of 16 bytes"),
            std::string::npos)
      << r.truncationMessage();
  // the complete recording said 10 rows: the shortfall is reported too
  EXPECT_NE(r.truncationMessage().find("meta.json says 10"), std::string::npos);
  ASSERT_EQ(r.data("q").rows(), 9);
  for (int i = 0; i < 9; ++i) {
    EXPECT_EQ(r.data("q")(i, 0), 1.0 * i);
    EXPECT_EQ(r.data("q")(i, 1), -1.0 * i);
  }
}

TEST(RecordingTest, TruncatedMarkerLineIsDropped) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp, /*close=*/false);
  Chop(dir + "/markers.jsonl", 4);
  Recording r = Recording::Open(dir);
  EXPECT_FALSE(r.isComplete());
  EXPECT_TRUE(r.truncated());
  EXPECT_NE(r.truncationMessage().find("markers.jsonl: last line 3 cut off"), std::string::npos);
  ASSERT_EQ(r.markers().size(), 2u);
  EXPECT_EQ(r.markers()[1].text, "m1");
  EXPECT_EQ(r.data("q").rows(), 10);
}

TEST(RecordingTest, BadMarkerLineNamesTheLine) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp);
  WriteFileAtomic(dir + "/markers.jsonl", "{\"t\":0,\"text\":\"a\"}\n{\"t\":\"x\"}\n");
  EXPECT_NE(ErrorOf(dir).find(dir + "/markers.jsonl: line 2: expected"), std::string::npos)
      << ErrorOf(dir);
}

TEST(RecordingTest, BrokenMetaJsonNamesFileAndPlace) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp);
  std::string good = ReadFile(dir + "/meta.json");

  WriteFileAtomic(dir + "/meta.json", "{\n  \"format\": \"teachbench-recording\",\n  oops\n}");
  EXPECT_EQ(ErrorOf(dir).rfind(dir + "/meta.json: line 3, column 3: invalid JSON", 0), 0u) << ErrorOf(dir);
  EXPECT_NE(ErrorOf(dir).find("the file is damaged (re-record or restore it)"), std::string::npos) << ErrorOf(dir);

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"version\": 1", "\"version\": 2");
  std::string e = ErrorOf(dir);
  EXPECT_EQ(e.rfind(dir + "/meta.json: " + LineOf(good, "\"version\": 1") + ": version: this file is version 2, newer", 0), 0u) << e;
  EXPECT_NE(e.find("update teachbench"), std::string::npos);

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"streams\"", "\"streamz\"");
  EXPECT_EQ(ErrorOf(dir), dir + "/meta.json: line 1: streams: missing; this key is required");

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"columns\": [\n        \"a\",\n        \"b\"\n      ]", "\"columns\": \"a\"");
  EXPECT_EQ(ErrorOf(dir), dir + "/meta.json: " + LineOf(good, "\"columns\": [") +
                              ": streams[0].columns: expected an array of strings, got string \"a\"");

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"kind\": \"joint_positions\"", "\"kind\": \"joints\"");
  EXPECT_EQ(ErrorOf(dir).rfind(dir + "/meta.json: " + LineOf(good, "\"kind\": \"joint_positions\"") +
                                   ": streams[0].kind: unknown kind 'joints'", 0),
            0u);

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"rate_hz\": 10.0", "\"rate_hz\": -1");
  EXPECT_EQ(ErrorOf(dir).rfind(dir + "/meta.json: " + LineOf(good, "\"rate_hz\": 10.0") +
                                   ": streams[0].rate_hz: expected a positive", 0),
            0u)
      << ErrorOf(dir);

  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "teachbench-recording", "something-else");
  EXPECT_NE(ErrorOf(dir).find("not a teachbench recording"), std::string::npos);

  fs::remove(dir + "/meta.json");
  EXPECT_EQ(ErrorOf(dir).rfind(dir + "/meta.json: missing", 0), 0u);
  EXPECT_EQ(ErrorOf(tmp / "nowhere"), tmp / "nowhere" + ": no such recording folder");
}

// meta.json by hand: an unknown key at the top or in a stream is refused,
// naming the key it was meant to be.
TEST(RecordingTest, UnknownMetaKeysAreRefused) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp);
  const std::string good = ReadFile(dir + "/meta.json");
  ReplaceInMeta(dir, "\"units\"", "\"unit\": [],\n      \"units\"");
  EXPECT_EQ(ErrorOf(dir).rfind(dir + "/meta.json: " + LineOf(good, "\"units\"") +
                                   ": streams[0].unit: unknown key; did you mean 'units'? known keys here: name, kind, "
                                   "file, columns, units, rate_hz, rows",
                               0),
            0u)
      << ErrorOf(dir);
  WriteFileAtomic(dir + "/meta.json", good);
  ReplaceInMeta(dir, "\"seed\"", "\"sede\": 3,\n  \"seed\"");
  EXPECT_NE(ErrorOf(dir).find(": sede: unknown key; did you mean 'seed'?"), std::string::npos) << ErrorOf(dir);
}

TEST(RecordingTest, BadStreamFilesNameTheFileAndTheFix) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp);
  std::string path = dir + "/q.bin";
  std::string good = ReadFile(path);

  Patch(path, 0, "XXXX", 4);
  EXPECT_EQ(ErrorOf(dir).rfind(path + ": header: bad magic", 0), 0u) << ErrorOf(dir);

  WriteFileAtomic(path, good);
  uint32_t v = 2;
  Patch(path, 8, &v, 4);
  EXPECT_EQ(ErrorOf(dir).rfind(path + ": header: stream format version 2 is newer", 0), 0u);

  WriteFileAtomic(path, good);
  uint32_t cols = 3;
  Patch(path, 16, &cols, 4);
  EXPECT_EQ(ErrorOf(dir).rfind(path + ": header: has 3 columns but meta.json lists 2", 0), 0u);

  WriteFileAtomic(path, good.substr(0, 20));
  EXPECT_EQ(ErrorOf(dir).rfind(path + ": header: file has 20 bytes", 0), 0u);

  fs::remove(path);
  EXPECT_EQ(ErrorOf(dir).rfind(path + ": cannot open", 0), 0u);
}

TEST(RecordingTest, IncompleteRecordingIsReadable) {
  TempDir tmp;
  std::string dir = MakeRecording(tmp, /*close=*/false);
  Recording r = Recording::Open(dir);
  EXPECT_FALSE(r.isComplete());
  EXPECT_FALSE(r.truncated());
  EXPECT_EQ(r.data("q").rows(), 10);
  EXPECT_EQ(r.markers().size(), 3u);
}

}  // namespace
}  // namespace tb
