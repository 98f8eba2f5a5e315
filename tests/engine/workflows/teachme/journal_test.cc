// The teaching journal: CRC-32 against the standard check values, records
// that read back bit for bit, a torn last record dropped and reported, damage
// before the end named by line, a newer version refused.
#include "engine/workflows/teachme/journal.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

void AppendRaw(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::app);
  f << bytes;
}

TeachRecord Confirm(int frame, double x) {
  TeachRecord r;
  r.op = TeachRecord::Op::kConfirm;
  r.frame = frame;
  r.x_gt = Eigen::VectorXd::Constant(10, x);
  r.prediction = Eigen::VectorXd::LinSpaced(10, -x, x);
  r.L_p2 = 0.1 * x;
  r.L_p3 = 1.0 / 3.0;
  return r;
}

TEST(Crc32, StandardCheckValues) {
  // the CRC-32/ISO-HDLC check value (the "123456789" test of every CRC catalogue)
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);
  EXPECT_EQ(Crc32(""), 0x00000000u);
  EXPECT_EQ(Crc32("a"), 0xE8B7BE43u);
  EXPECT_EQ(Crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(TeachJournal, RecordsReadBackBitForBit) {
  TempDir dir;
  const std::string p = dir / "journal.tbj";
  {
    TeachJournal j(p, true);
    TeachRecord a = Confirm(3, 0.1 + 0.2);  // 0.30000000000000004
    TeachRecord s;
    s.op = TeachRecord::Op::kSkip;
    s.frame = 4;
    s.reason = "body half outside the view, \"glitch\"";
    TeachRecord u;
    u.op = TeachRecord::Op::kUndo;
    u.frame = 3;
    j.append(a);
    j.append(s);
    j.append(u);
    EXPECT_EQ(u.seq, 3);
  }
  EXPECT_EQ(ReadFile(p).rfind("# teachbench teaching journal, version 2\n", 0), 0u);
  TeachJournal j(p, false);
  ASSERT_EQ(j.records().size(), 3u);
  EXPECT_TRUE(j.torn().empty());
  const TeachRecord& a = j.records()[0];
  EXPECT_EQ(a.op, TeachRecord::Op::kConfirm);
  EXPECT_EQ(a.frame, 3);
  EXPECT_EQ(a.x_gt[0], 0.1 + 0.2);  // exact
  EXPECT_EQ(a.prediction, Eigen::VectorXd::LinSpaced(10, -(0.1 + 0.2), 0.1 + 0.2));
  EXPECT_EQ(a.L_p3, 1.0 / 3.0);
  EXPECT_EQ(j.records()[1].reason, "body half outside the view, \"glitch\"");
  EXPECT_EQ(j.records()[2].op, TeachRecord::Op::kUndo);
}

TEST(TeachJournal, TornLastRecordIsDroppedReportedAndCut) {
  TempDir dir;
  const std::string p = dir / "journal.tbj";
  {
    TeachJournal j(p, true);
    for (int i = 0; i < 3; ++i) {
      TeachRecord r = Confirm(i, 0.1 * i);
      j.append(r);
    }
  }
  const std::string good = ReadFile(p);
  // a write cut short by a kill: no newline
  AppendRaw(p, "0badf00d {\"seq\":4,\"op\":\"confi");
  {
    TeachJournal j(p, true);
    EXPECT_EQ(j.records().size(), 3u);
    EXPECT_EQ(j.torn(), p + ": line 5: torn last record dropped (no newline at the end)");
    EXPECT_EQ(ReadFile(p), good);  // cut, so the next append starts a clean line
    TeachRecord r = Confirm(7, 0.7);
    j.append(r);
    EXPECT_EQ(r.seq, 4);
  }
  {
    TeachJournal j(p, false);
    EXPECT_TRUE(j.torn().empty());
    ASSERT_EQ(j.records().size(), 4u);
    EXPECT_EQ(j.records()[3].frame, 7);
  }
  // a complete last line whose bytes did not all reach the disk
  std::string text = ReadFile(p);
  text[text.size() - 5] ^= 0x01;
  WriteFileAtomic(p, text);
  TeachJournal j(p, false);
  EXPECT_EQ(j.records().size(), 3u);
  EXPECT_NE(j.torn().find(p + ": line 5: torn last record dropped (checksum mismatch"), std::string::npos)
      << j.torn();
}

TEST(TeachJournal, DamageBeforeTheEndNamesTheLine) {
  TempDir dir;
  const std::string p = dir / "journal.tbj";
  {
    TeachJournal j(p, true);
    for (int i = 0; i < 4; ++i) {
      TeachRecord r = Confirm(i, 0.1 * i);
      j.append(r);
    }
  }
  std::string text = ReadFile(p);
  // line 3 (the second record): change a digit of its frame
  size_t at = text.find("\"frame\":1");
  ASSERT_NE(at, std::string::npos);
  text[at + 8] = '5';
  WriteFileAtomic(p, text);
  const std::string e = ErrorOf([&] { TeachJournal j(p, false); });
  EXPECT_EQ(e.rfind(p + ": line 3: checksum mismatch (stored ", 0), 0u) << e;
  EXPECT_NE(e.find("damaged before its end"), std::string::npos);

  WriteFileAtomic(p, "# teachbench teaching journal, version 3\n");
  EXPECT_EQ(ErrorOf([&] { TeachJournal j(p, false); }),
            p + ": line 1: version 3 is not one this teachbench reads (2); use a newer teachbench");
  // version 1 (before cancel_update) still reads
  WriteFileAtomic(p, "# teachbench teaching journal, version 1\n");
  EXPECT_EQ(ErrorOf([&] { TeachJournal j(p, false); }), "(no error)");
  WriteFileAtomic(p, "clip,frame\n");
  EXPECT_NE(ErrorOf([&] { TeachJournal j(p, false); }).find(p + ": line 1: expected"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { TeachJournal j(dir / "none.tbj", false); }).find("no teaching journal here"),
            std::string::npos);
}

// Numbers that are not whole or do not fit (get<int>() of 1e300 was undefined
// behaviour, UBSan's report in fuzz_teach_journal) make a bad record: the
// journal names the line, or drops a last one as torn.
TEST(TeachJournal, NumbersThatDoNotFitAreBadRecords) {
  auto line = [](const std::string& body) {
    char crc[16];
    std::snprintf(crc, sizeof crc, "%08x ", unsigned(Crc32(body)));
    return crc + body + "\n";
  };
  const std::string header = "# teachbench teaching journal, version 1\n";
  const std::string undo_1e300 = line(R"({"seq":1,"op":"undo","frame":1e300})");
  const std::string e = ErrorOf([&] { ParseTeachJournal(header + undo_1e300 + line(R"({"seq":2,"op":"update_now"})"), "j.tbj"); });
  EXPECT_EQ(e.rfind("j.tbj: line 2: bad record: frame: expected a whole number in -1..2147483647", 0), 0u) << e;
  const TeachJournalText torn = ParseTeachJournal(header + line(R"({"seq":1e300,"op":"update_now"})"), "j.tbj");
  EXPECT_TRUE(torn.records.empty());
  EXPECT_NE(torn.torn.find("j.tbj: line 2: torn last record dropped (bad record: seq: expected a whole number"),
            std::string::npos)
      << torn.torn;
  const TeachJournalText ok = ParseTeachJournal(header + line(R"({"seq":1,"op":"update","update":1,"taught":8})"), "j.tbj");
  ASSERT_EQ(ok.records.size(), 1u);
  EXPECT_EQ(ok.records[0].taught, 8);
}

}  // namespace
}  // namespace tb
