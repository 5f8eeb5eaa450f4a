// aegsbfn/io/byte_reader.hpp - reads the fields ByteWriter wrote, with bounds
// checks on every read.
//
// A reader covers a span of a file and knows where that span starts in the
// file, so each error is a CheckpointError naming the field and its absolute
// byte offset. Nothing is ever read past the end of the span; a string or
// count longer than what is left is an error before any allocation.
//
// Thread safety: a plain value over borrowed bytes; one reader per thread.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/io/checkpoint_error.hpp"

namespace aegsbfn::io {

class ByteReader {
 public:
  /// @param bytes the span to read (borrowed; must outlive the reader).
  /// @param source file name used in error messages.
  /// @param baseOffset offset of bytes[0] within the file.
  ByteReader(std::span<const std::uint8_t> bytes, std::string source, std::int64_t baseOffset = 0)
      : bytes_(bytes), source_(std::move(source)), base_(baseOffset) {}

  std::uint8_t u8(std::string_view field) { return std::uint8_t(getLittleEndian(field, 1)); }
  std::uint16_t u16(std::string_view field) { return std::uint16_t(getLittleEndian(field, 2)); }
  std::uint32_t u32(std::string_view field) { return std::uint32_t(getLittleEndian(field, 4)); }
  std::uint64_t u64(std::string_view field) { return getLittleEndian(field, 8); }
  std::int64_t i64(std::string_view field) {
    return static_cast<std::int64_t>(getLittleEndian(field, 8));
  }
  float f32(std::string_view field) { return std::bit_cast<float>(u32(field)); }
  double f64(std::string_view field) { return std::bit_cast<double>(u64(field)); }

  /// A float or double in its own width, any value.
  template <class Scalar>
  Scalar scalar(std::string_view field) {
    if constexpr (std::is_same_v<Scalar, float>)
      return f32(field);
    else
      return f64(field);
  }

  /// A float or double that must be finite.
  template <class Scalar>
  Scalar finite(std::string_view field) {
    const std::int64_t at = offset();
    const Scalar v = scalar<Scalar>(field);
    if (!std::isfinite(v)) fail(field, at, concat("expected a finite value, got ", v));
    return v;
  }

  /// A u32-prefixed string of at most maxLength bytes.
  std::string string(std::string_view field, std::uint32_t maxLength) {
    const std::int64_t at = offset();
    const std::uint32_t n = u32(field);
    if (n > maxLength)
      fail(field, at, concat("expected a string of at most ", maxLength, " bytes, got ", n));
    require(field, n);
    std::string s(reinterpret_cast<const char*>(bytes_.data() + pos_), n);
    pos_ += n;
    return s;
  }

  /// The next n bytes as a sub-span (no copy).
  std::span<const std::uint8_t> raw(std::string_view field, std::size_t n) {
    require(field, n);
    const auto s = bytes_.subspan(pos_, n);
    pos_ += n;
    return s;
  }

  /// Throws unless at least n bytes are left (used before reading n items).
  void require(std::string_view field, std::size_t n) const {
    if (n > remaining())
      fail(field, offset(),
           concat("needs ", n, " bytes but only ", remaining(), " remain (truncated or corrupt)"));
  }

  /// Throws unless every byte has been consumed.
  void expectEnd(std::string_view what) const {
    if (remaining() != 0) fail(what, offset(), concat(remaining(), " unexpected trailing bytes"));
  }

  [[noreturn]] void fail(std::string_view field, std::int64_t at, std::string problem) const {
    throw CheckpointError(source_, std::string(field), at, std::move(problem));
  }
  /// Fails at the current offset.
  [[noreturn]] void fail(std::string_view field, std::string problem) const {
    fail(field, offset(), std::move(problem));
  }

  [[nodiscard]] std::size_t remaining() const noexcept { return bytes_.size() - pos_; }
  /// Absolute offset of the next byte in the file.
  [[nodiscard]] std::int64_t offset() const noexcept { return base_ + std::int64_t(pos_); }
  [[nodiscard]] const std::string& source() const noexcept { return source_; }

 private:
  std::uint64_t getLittleEndian(std::string_view field, int width) {
    require(field, std::size_t(width));
    std::uint64_t v = 0;
    for (int k = 0; k < width; ++k) v |= std::uint64_t(bytes_[pos_ + std::size_t(k)]) << (8 * k);
    pos_ += std::size_t(width);
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::string source_;
  std::int64_t base_;
  std::size_t pos_ = 0;
};

}  // namespace aegsbfn::io
