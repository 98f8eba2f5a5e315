#include "engine/core/zip_check.h"

#include <cstdint>
#include <string_view>

#include <zlib.h>

#include "engine/core/crc32.h"
#include "engine/core/error.h"

namespace tb {
namespace {

constexpr size_t kEocdSize = 22;            // end of central directory record, without its comment
constexpr size_t kCentralSize = 46;         // a central directory header, without name, extra, comment
constexpr size_t kLocalSize = 30;           // a local file header, without name and extra
constexpr uint64_t kMaxEntries = 1'000'000;  // a model has a few dozen
constexpr uint64_t kMaxInflated = uint64_t(1) << 30;  // a compressed entry is code or a manifest

// Inflates raw deflate data into exactly `size` bytes; false when the data is
// damaged or inflates to another size.
bool Inflate(std::string_view packed, uint64_t size, std::string* out) {
  out->assign(size_t(size), '\0');
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return false;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  z.avail_in = uInt(packed.size());
  z.next_out = reinterpret_cast<Bytef*>(out->data());
  z.avail_out = uInt(size);
  const int rc = inflate(&z, Z_FINISH);
  const bool ok = rc == Z_STREAM_END && z.total_out == size;
  inflateEnd(&z);
  return ok;
}

class Zip {
 public:
  Zip(const std::string& path, const std::string& d, const std::string& kind) : path_(path), d_(d), kind_(kind) {}

  void check() {
    const size_t eocd = findEocd();
    uint64_t entries = u16(eocd + 10), cd_size = u32(eocd + 12), cd_offset = u32(eocd + 16);
    if (entries == 0xffff || cd_size == 0xffffffffu || cd_offset == 0xffffffffu) {  // zip64
      if (eocd < 20 || u32(eocd - 20) != 0x07064b50u) fail("its zip64 end record has no locator");
      const uint64_t at = u64(eocd - 12);
      if (at > eocd - 20 || eocd - 20 - at < 56 || u32(size_t(at)) != 0x06064b50u) fail("its zip64 end record is not where its locator says");
      entries = u64(size_t(at) + 32);
      cd_size = u64(size_t(at) + 40);
      cd_offset = u64(size_t(at) + 48);
    }
    if (entries == 0) fail("it is an empty zip archive");
    if (entries > kMaxEntries) fail("it claims " + std::to_string(entries) + " entries");
    if (cd_offset > eocd || cd_size > eocd - cd_offset) fail("its central directory lies outside the file");
    size_t at = size_t(cd_offset);
    const size_t end = size_t(cd_offset + cd_size);
    for (uint64_t i = 0; i < entries; ++i) at = entry(at, end, i);
    if (at != end) fail("its central directory holds more than its " + std::to_string(entries) + " entries");
    // a torch archive: every entry under one folder, which holds data.pkl and version
    if (!has_data_pkl_ || !has_version_)
      ThrowUserError(path_, "", "not " + kind_ + " (a zip archive, but not one torch wrote: no " +
                                    (has_data_pkl_ ? "version" : "data.pkl") + " entry in its folder " + Shown(top_) + ")");
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    ThrowUserError(path_, "", "not " + kind_ + " (a damaged or incomplete zip archive: " + why +
                                  "); write it again, or use the copy it came from");
  }
  uint32_t u16(size_t i) const { return uint32_t(uint8_t(d_[i])) | uint32_t(uint8_t(d_[i + 1])) << 8; }
  uint32_t u32(size_t i) const { return u16(i) | u16(i + 2) << 16; }
  uint64_t u64(size_t i) const { return uint64_t(u32(i)) | uint64_t(u32(i + 4)) << 32; }

  // The end record: the last signature whose comment ends the file.
  size_t findEocd() const {
    if (d_.size() < kEocdSize) fail("shorter than a zip end record");
    const size_t lowest = d_.size() > kEocdSize + 65535 ? d_.size() - kEocdSize - 65535 : 0;
    for (size_t at = d_.size() - kEocdSize + 1; at-- > lowest;)
      if (u32(at) == 0x06054b50u && at + kEocdSize + u16(at + 20) == d_.size()) return at;
    fail("no end record: cut short or another kind of file");
  }

  // Checks entry `i`, whose central header is at `at` (before `end`); returns where the next starts.
  size_t entry(size_t at, size_t end, uint64_t i) {
    const std::string which = "entry " + std::to_string(i + 1);
    if (end - at < kCentralSize || u32(at) != 0x02014b50u) fail(which + " of the central directory is missing");
    const uint32_t flags = u16(at + 8), method = u16(at + 10), crc = u32(at + 16);
    uint64_t packed = u32(at + 20), size = u32(at + 24), local = u32(at + 42);
    const size_t name_len = u16(at + 28), extra_len = u16(at + 30), comment_len = u16(at + 32);
    if (end - at - kCentralSize < name_len + extra_len + comment_len) fail(which + "'s name runs past the directory");
    const std::string_view name(d_.data() + at + kCentralSize, name_len);
    const std::string named = which + " (" + Shown(name) + ")";
    const size_t slash = name.find('/');
    if (slash == std::string_view::npos || slash == 0)
      ThrowUserError(path_, "", "not " + kind_ + " (a zip archive, but not one torch wrote: " + named + " is not in a folder)");
    if (i == 0) top_ = std::string(name.substr(0, slash));
    if (name.substr(0, slash) != top_)
      ThrowUserError(path_, "", "not " + kind_ + " (a zip archive, but not one torch wrote: " + named +
                                    " is outside the folder " + Shown(top_) + " of the others)");
    has_data_pkl_ = has_data_pkl_ || name.substr(slash + 1) == "data.pkl";
    has_version_ = has_version_ || name.substr(slash + 1) == "version";
    // zip64 sizes and offset, in that order, for the fields that are all ones
    size_t x = at + kCentralSize + name_len;
    const size_t x_end = x + extra_len;
    while (x + 4 <= x_end) {
      const uint32_t id = u16(x), len = u16(x + 2);
      if (x + 4 + len > x_end) fail(named + " has a cut extra field");
      if (id == 0x0001) {
        size_t k = x + 4;
        for (uint64_t* field : {&size, &packed, &local}) {
          if (*field != 0xffffffffu) continue;
          if (k + 8 > x + 4 + len) fail(named + " lacks its zip64 sizes");
          *field = u64(k);
          k += 8;
        }
      }
      x += 4 + len;
    }
    if (flags & 1u) fail(named + " is encrypted");
    // torch stores tensors; torch.jit.save from Python deflates the code entries
    if (method != 0 && method != 8)
      fail(named + " is compressed with method " + std::to_string(method) + "; torch writes stored or deflated entries");
    if (method == 0 && packed != size) fail(named + " has a stored size unlike its size");
    if (method == 8 && size > kMaxInflated) fail(named + " inflates to more than 1 GB");
    // the local header, then the data
    if (local > d_.size() || d_.size() - local < kLocalSize || u32(size_t(local)) != 0x04034b50u)
      fail(named + "'s local header is not where the directory says");
    const uint64_t data = local + kLocalSize + u16(size_t(local) + 26) + u16(size_t(local) + 28);
    if (data > d_.size() || packed > d_.size() - data) fail(named + "'s data runs past the end of the file");
    std::string_view bytes(d_.data() + data, size_t(packed));
    std::string inflated;
    if (method == 8) {
      if (packed > uInt(-1) || !Inflate(bytes, size, &inflated)) fail(named + "'s deflated data is damaged");
      bytes = inflated;
    }
    if (Crc32(bytes) != crc) fail(named + "'s data does not match its CRC-32");
    return at + kCentralSize + name_len + extra_len + comment_len;
  }

  static std::string Shown(std::string_view s) {
    std::string out(s.substr(0, 48));
    for (char& c : out)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
    return out;
  }

  const std::string& path_;
  const std::string& d_;
  const std::string& kind_;
  std::string top_;  // the folder every entry is in
  bool has_data_pkl_ = false, has_version_ = false;
};

}  // namespace

void CheckTorchArchive(const std::string& path, const std::string& bytes, const std::string& kind) {
  Zip(path, bytes, kind).check();
}

}  // namespace tb
