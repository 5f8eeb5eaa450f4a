// aegsbfn/io/byte_writer.hpp - appends fixed-width fields to a byte buffer,
// little-endian whatever the host, one field at a time (no struct dumps).
//
// Integers are written as their two's-complement bytes, least significant
// first; float and double as the IEEE-754 bit pattern of the same width
// (std::bit_cast), so every value, including -0.0, round-trips exactly.
// Strings are a u32 byte count followed by the bytes (no terminator).
//
// Thread safety: a plain value; one writer per thread.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace aegsbfn::io {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void u16(std::uint16_t v) { putLittleEndian(v, 2); }
  void u32(std::uint32_t v) { putLittleEndian(v, 4); }
  void u64(std::uint64_t v) { putLittleEndian(v, 8); }
  void i64(std::int64_t v) { putLittleEndian(static_cast<std::uint64_t>(v), 8); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }

  /// A float or double in its own width.
  template <class Scalar>
  void scalar(Scalar v) {
    static_assert(std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>,
                  "ByteWriter::scalar: Scalar must be float or double");
    if constexpr (std::is_same_v<Scalar, float>)
      f32(v);
    else
      f64(v);
  }

  /// u32 length, then the bytes.
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    raw(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  }

  void raw(std::span<const std::uint8_t> b) { bytes_.insert(bytes_.end(), b.begin(), b.end()); }

  /// Overwrites 4 bytes at an earlier position (for lengths known only later).
  void patchU32(std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes_[at + std::size_t(k)] = std::uint8_t(v >> (8 * k));
  }
  /// Overwrites 8 bytes at an earlier position.
  void patchU64(std::size_t at, std::uint64_t v) {
    for (int k = 0; k < 8; ++k) bytes_[at + std::size_t(k)] = std::uint8_t(v >> (8 * k));
  }

  [[nodiscard]] std::size_t size() const noexcept { return bytes_.size(); }
  [[nodiscard]] const std::vector<std::uint8_t>& bytes() const noexcept { return bytes_; }
  [[nodiscard]] std::vector<std::uint8_t> take() noexcept { return std::move(bytes_); }

 private:
  void putLittleEndian(std::uint64_t v, int width) {
    for (int k = 0; k < width; ++k) bytes_.push_back(std::uint8_t(v >> (8 * k)));
  }

  std::vector<std::uint8_t> bytes_;
};

}  // namespace aegsbfn::io
