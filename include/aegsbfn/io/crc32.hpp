// aegsbfn/io/crc32.hpp - CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320),
// the checksum that guards every checkpoint file.
//
// The same CRC as zlib's crc32() and PNG: crc32("123456789") == 0xCBF43926.
// The 256-entry table is built at compile time, so the header has no state.
// Incremental use: crc = crc32Update(crc32Update(0, a), b) == crc32(a + b).
//
// Thread safety: pure functions.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace aegsbfn::io {

namespace detail {
inline constexpr std::array<std::uint32_t, 256> crc32Table = [] {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}();
}  // namespace detail

/// Continues a CRC-32 over more bytes; start with crc = 0.
[[nodiscard]] constexpr std::uint32_t crc32Update(std::uint32_t crc,
                                                  std::span<const std::uint8_t> bytes) noexcept {
  crc = ~crc;
  for (const std::uint8_t b : bytes) crc = detail::crc32Table[(crc ^ b) & 0xFFU] ^ (crc >> 8);
  return ~crc;
}

/// CRC-32 of a byte range.
[[nodiscard]] constexpr std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  return crc32Update(0, bytes);
}

}  // namespace aegsbfn::io
