// CRC-32 (IEEE 802.3 polynomial, the same value as zlib's crc32()). The journal checksums each
// record with it and results.h5 carries one over the whole file, to recognise torn writes and
// damage before anything is parsed.
#pragma once

#include <cstdint>
#include <string_view>

namespace interlock {

// CRC of `data`, continuing from `crc` (0 to start).
std::uint32_t Crc32(std::string_view data, std::uint32_t crc = 0);

}  // namespace interlock
