// Internal: the CRC-32 (zlib's, the one of gzip and PNG) that closes sfx's binary descriptors.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <zlib.h>

namespace sfx::detail {

inline std::uint32_t crc32_of(const char* data, std::size_t length) {
  uLong crc = crc32(0L, Z_NULL, 0);
  std::size_t done = 0;
  while (done < length) {  // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(length - done, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data + done), chunk);
    done += chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace sfx::detail
