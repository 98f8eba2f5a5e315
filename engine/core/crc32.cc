#include "engine/core/crc32.h"

#include <zlib.h>

namespace tb {

std::uint32_t Crc32(std::string_view data) {
  // zlib's CRC-32 is this one (zip's); crc32_z takes a size_t length, so any size at once
  return static_cast<std::uint32_t>(
      ::crc32_z(0UL, reinterpret_cast<const Bytef*>(data.data()), static_cast<z_size_t>(data.size())));
}

}  // namespace tb
