// The zip check every .pt passes before libtorch reads it (engine/core/zip_check.h),
// on archives libtorch and PyTorch wrote (the bundled AMI generator's weights,
// tests/data/small_state_dict.pt from torch.save), then on
// copies damaged the ways files get damaged: cut short, a flipped bit in an
// entry's data, an entry moved, compressed, another kind of file. The zip64
// form of the same archive is built here by the zip specification (APPNOTE
// 4.3.14-4.3.15) and must pass too.
#include "engine/core/zip_check.h"

#include <cstdint>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"

namespace tb {
namespace {

using ::testing::HasSubstr;

std::string Bundled() { return ReadFile(std::string(TB_ASSETS_DIR) + "/ami/models/fist_bump.pt"); }

std::string ErrorOf(const std::string& bytes) {
  try {
    CheckTorchArchive("w.pt", bytes, "a state dict");
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    return m;
  }
  return "(no error)";
}

uint32_t U32(const std::string& d, size_t i) {
  uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = v << 8 | uint8_t(d[i + size_t(k)]);
  return v;
}
void Put(std::string& d, size_t i, uint64_t v, int bytes) {
  for (int k = 0; k < bytes; ++k) d[i + size_t(k)] = char((v >> (8 * k)) & 0xff);
}
size_t Eocd(const std::string& d) { return d.rfind(std::string("PK\x05\x06", 4)); }

TEST(ZipCheck, ArchivesLibtorchAndPyTorchWrotePass) {
  EXPECT_EQ(ErrorOf(Bundled()), "(no error)");
  // torch.save from Python (Debian's python3-torch), a two-tensor state dict
  EXPECT_EQ(ErrorOf(ReadFile(std::string(TB_TEST_DATA_DIR) + "/small_state_dict.pt")), "(no error)");
}

TEST(ZipCheck, DamagedCopiesAreRefusedNamingWhatIsWrong) {
  const std::string d = Bundled();
  const size_t eocd = Eocd(d);
  ASSERT_NE(eocd, std::string::npos);
  const size_t cd = U32(d, eocd + 16);
  EXPECT_THAT(ErrorOf("hello"), HasSubstr("w.pt: not a state dict (a damaged or incomplete zip archive: shorter than a zip end record)"));
  EXPECT_THAT(ErrorOf(d.substr(0, d.size() / 2)), HasSubstr("no end record: cut short or another kind of file"));
  EXPECT_THAT(ErrorOf(std::string(4096, 'x')), HasSubstr("no end record"));
  // one bit of the first entry's data (after its 30-byte local header and name)
  std::string flipped = d;
  const size_t data = 30 + (uint8_t(d[26]) | uint8_t(d[27]) << 8) + (uint8_t(d[28]) | uint8_t(d[29]) << 8);
  flipped[data] = char(flipped[data] ^ 0x10);
  EXPECT_THAT(ErrorOf(flipped), HasSubstr("entry 1 ("));
  EXPECT_THAT(ErrorOf(flipped), HasSubstr("'s data does not match its CRC-32"));
  // one field of the first central-directory entry changed: (offset in the
  // entry, value, bytes, what the error says)
  struct Field {
    size_t at;
    uint64_t value;
    int bytes;
    const char* message;
  };
  const Field fields[] = {
      {42, 7, 4, "'s local header is not where the directory says"},  // its local header's offset
      {10, 12, 2, "is compressed with method 12"},  // bzip2: torch writes stored or deflated entries
      {10, 8, 2, "'s deflated data is damaged"},    // stored data marked deflated does not inflate
      {20, 0x7fffffff, 4, "has a stored size unlike its size"},  // the packed size alone
  };
  for (const Field& f : fields) {
    std::string changed = d;
    Put(changed, cd + f.at, f.value, f.bytes);
    EXPECT_THAT(ErrorOf(changed), HasSubstr(f.message)) << f.at;
  }
  // both sizes past the end of the file
  std::string big = d;
  Put(big, cd + 20, 0x7fffffff, 4);
  Put(big, cd + 24, 0x7fffffff, 4);
  EXPECT_THAT(ErrorOf(big), HasSubstr("'s data runs past the end of the file"));
  // more entries claimed than the directory holds
  std::string more = d;
  Put(more, eocd + 10, U32(d, eocd + 10) + 1, 2);
  EXPECT_THAT(ErrorOf(more), HasSubstr("of the central directory is missing"));
  // the directory's offset outside the file
  std::string outside = d;
  Put(outside, eocd + 16, d.size() + 5, 4);
  EXPECT_THAT(ErrorOf(outside), HasSubstr("its central directory lies outside the file"));
}

// tests/data/deflated.zip, written by Python's zipfile in torch's layout: a
// deflated entry (as torch.jit.save writes code), data.pkl and version stored.
TEST(ZipCheck, DeflatedEntriesAreInflatedAndChecked) {
  const std::string d = ReadFile(std::string(TB_TEST_DATA_DIR) + "/deflated.zip");
  EXPECT_EQ(ErrorOf(d), "(no error)");
  // a byte inside the deflated stream of the first entry: it no longer inflates, or not to its CRC
  std::string damaged = d;
  const size_t data = 30 + (uint8_t(d[26]) | uint8_t(d[27]) << 8) + (uint8_t(d[28]) | uint8_t(d[29]) << 8);
  damaged[data + 20] = char(damaged[data + 20] ^ 0x5a);
  EXPECT_THAT(ErrorOf(damaged), HasSubstr("entry 1 (archive/code/model.py)'s "));
  // its size made one larger: it inflates to another size
  std::string longer = d;
  const size_t cd = U32(d, Eocd(d) + 16);
  Put(longer, cd + 24, U32(d, cd + 24) + 1, 4);
  EXPECT_THAT(ErrorOf(longer), HasSubstr("entry 1 (archive/code/model.py)'s deflated data is damaged"));
}

// Sound zip archives that torch did not write: refused before libtorch.
TEST(ZipCheck, AZipOfAnotherLayoutIsRefused) {
  EXPECT_EQ(ErrorOf(ReadFile(std::string(TB_TEST_DATA_DIR) + "/other_kind.zip")),
            "w.pt: not a state dict (a zip archive, but not one torch wrote: no data.pkl entry in its folder notes)");
  // the bundled archive with its first entry's name moved to another folder ("archive/data/0" -> "archiveXdata/0")
  std::string d = Bundled();
  const size_t cd = U32(d, Eocd(d) + 16);
  d[cd + 46 + 7] = 'X';
  EXPECT_THAT(ErrorOf(d), HasSubstr("entry 2 (archive/data/1) is outside the folder archiveXdata of the others"));
}

TEST(ZipCheck, TheZip64FormOfTheArchivePasses) {
  const std::string d = Bundled();
  const size_t eocd = Eocd(d);
  const uint64_t entries = uint8_t(d[eocd + 10]) | uint8_t(d[eocd + 11]) << 8;
  const uint64_t cd_size = U32(d, eocd + 12), cd_offset = U32(d, eocd + 16);
  // zip64 end record (56 bytes), its locator (20), then the old record with
  // its counts, size and offset all ones
  std::string z(d.substr(0, eocd));
  const size_t record = z.size();
  z += std::string("PK\x06\x06", 4) + std::string(52, '\0');
  Put(z, record + 4, 44, 8);        // size of the rest of the record
  Put(z, record + 24, entries, 8);  // entries on this disk
  Put(z, record + 32, entries, 8);  // entries in all
  Put(z, record + 40, cd_size, 8);
  Put(z, record + 48, cd_offset, 8);
  const size_t locator = z.size();
  z += std::string("PK\x06\x07", 4) + std::string(16, '\0');
  Put(z, locator + 8, record, 8);
  Put(z, locator + 16, 1, 4);  // disks
  std::string end = d.substr(eocd);
  Put(end, 8, 0xffff, 2);
  Put(end, 10, 0xffff, 2);
  Put(end, 12, 0xffffffffu, 4);
  Put(end, 16, 0xffffffffu, 4);
  z += end;
  EXPECT_EQ(ErrorOf(z), "(no error)");
  // and its locator pointing at the wrong place
  std::string wrong = z;
  Put(wrong, locator + 8, record + 1, 8);
  EXPECT_THAT(ErrorOf(wrong), HasSubstr("its zip64 end record is not where its locator says"));
}

}  // namespace
}  // namespace tb
