// examples/common/number_parse.hpp - the one reader of numbers a learning
// program uses, for command-line flags and YAML config values alike, so that
// both say the same thing about the same text.
//
// Whole numbers are decimal digits with an optional leading '-', read into
// their type exactly: a value outside [lo, hi] is an error, never wrapped or
// saturated ("-1" for a seed, "99999999999999999999" for a trial count).
// Reals are decimal or exponent notation (std::from_chars), finite and
// within the range of a double; "nan", "inf" and "1e999" are errors.
// Each parser returns the value or an empty optional with `why` set to
// "expected ..., got '<text>'"; callers put the key or flag in front.
//
// Thread safety: pure functions.
#pragma once

#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace aegsbfn::examples {

/// Reads a whole number in [lo, hi]. @param why receives the problem on failure.
template <class Int>
[[nodiscard]] std::optional<Int> parseWholeNumber(std::string_view text, Int lo, Int hi,
                                                  std::string& why) {
  static_assert(std::is_integral_v<Int>);
  const std::string range = "expected a whole number from " + std::to_string(lo) + " to " +
                            std::to_string(hi) + ", got '" + std::string(text) + "'";
  const bool digits = !text.empty() && text.find_first_not_of("0123456789", text[0] == '-') ==
                                           std::string_view::npos;
  if (!digits || text == "-") {
    why = range;
    return std::nullopt;
  }
  if (text[0] == '-') {
    if constexpr (std::is_signed_v<Int>) {
      long long v = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
      if (r.ec == std::errc() && r.ptr == text.data() + text.size() &&
          v >= static_cast<long long>(lo) && v <= static_cast<long long>(hi))
        return static_cast<Int>(v);
    }
    why = range;  // out of range, or below 0 for an unsigned type (never wrapped)
    return std::nullopt;
  }
  unsigned long long v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() ||
      v > static_cast<unsigned long long>(hi) ||
      (lo > 0 && v < static_cast<unsigned long long>(lo))) {
    why = range;
    return std::nullopt;
  }
  return static_cast<Int>(v);
}

/// Reads a finite real number. @param why receives the problem on failure.
[[nodiscard]] inline std::optional<double> parseRealNumber(std::string_view text,
                                                           std::string& why) {
  double v = 0.0;
  std::string_view s = text;
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);  // YAML allows "+1.5"
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  const bool ok = !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size() &&
                  std::isfinite(v) && s.find_first_of("nNiI") == std::string_view::npos;
  if (!ok) {
    why = r.ec == std::errc::result_out_of_range
              ? "expected a finite number within the range of a double (magnitude 2.2e-308 to "
                "1.8e308, or 0), got '" +
                    std::string(text) + "'"
              : "expected a finite number, got '" + std::string(text) + "'";
    return std::nullopt;
  }
  return v;
}

}  // namespace aegsbfn::examples
