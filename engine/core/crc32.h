// CRC-32 as zip and PNG use it (polynomial 0xEDB88320, reflected, init and
// final xor 0xFFFFFFFF): Crc32("123456789") == 0xCBF43926, by zlib's crc32_z.
// The TeachMe journal checks its records with it, the model loaders the
// entries of a .pt.
#pragma once

#include <cstdint>
#include <string_view>

namespace tb {

std::uint32_t Crc32(std::string_view data);

}  // namespace tb
