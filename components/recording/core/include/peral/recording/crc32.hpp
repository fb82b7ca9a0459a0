#pragma once
// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), as MCAP uses for chunks and the summary.
#include <cstddef>
#include <cstdint>

namespace peral::recording {

/// Continue a CRC over `n` more bytes; start with crc = 0.
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t n);
inline std::uint32_t crc32(const void* data, std::size_t n) {
  return crc32_update(0, data, n);
}

}  // namespace peral::recording
