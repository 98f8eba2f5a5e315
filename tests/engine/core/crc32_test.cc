// Crc32 (zlib's crc32_z) against the published check values of CRC-32/ISO-HDLC
// and against the algorithm written out bit by bit, over lengths that take
// zlib's short, aligned and long paths.
#include "engine/core/crc32.h"

#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace tb {
namespace {

// The reflected polynomial 0xEDB88320, one bit at a time (no table).
std::uint32_t BitwiseCrc32(const std::string& data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : data) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32Test, PublishedCheckValues) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926u);  // the check value of every CRC catalogue
  EXPECT_EQ(Crc32(""), 0x00000000u);
  EXPECT_EQ(Crc32("a"), 0xE8B7BE43u);
  EXPECT_EQ(Crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
  EXPECT_EQ(Crc32(std::string(32, '\0')), 0x190A55ADu);  // 32 zero bytes
}

TEST(Crc32Test, EqualsTheBitwiseAlgorithmAtEveryLength) {
  std::mt19937 rng(3);
  for (size_t n : {1u, 3u, 7u, 8u, 15u, 16u, 31u, 63u, 64u, 255u, 1000u, 4096u, 65537u, 1u << 20}) {
    std::string data(n, '\0');
    for (char& c : data) c = char(rng() & 0xFFu);
    EXPECT_EQ(Crc32(data), BitwiseCrc32(data)) << n << " bytes";
    // and from an odd address (zlib aligns before its word-wise loop)
    EXPECT_EQ(Crc32(std::string_view(data).substr(1)), BitwiseCrc32(data.substr(1))) << n << " bytes, offset 1";
  }
}

}  // namespace
}  // namespace tb
