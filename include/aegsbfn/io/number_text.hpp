// aegsbfn/io/number_text.hpp - numbers as text for logs, checkpoint info
// blocks and messages: std::to_chars, the shortest text that reads back to
// the same value (0.1 -> "0.1", not "0.10000000000000001").
//
// Thread safety: pure functions.
#pragma once

#include <charconv>
#include <string>

namespace aegsbfn::io {

/// Shortest round-trip text of a double.
[[nodiscard]] inline std::string formatNumber(double v) {
  char buffer[64];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, res.ptr);
}

/// Decimal text of an integer.
template <class Int>
[[nodiscard]] std::string formatInteger(Int v) {
  char buffer[32];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, res.ptr);
}

}  // namespace aegsbfn::io
