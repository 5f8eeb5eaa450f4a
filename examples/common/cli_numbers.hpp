// examples/common/cli_numbers.hpp - numeric command-line options read by the
// config's number parser (number_parse.hpp), for the programs whose numeric
// flags are not config keys (aegsbfn-run, aegsbfn-servo-sim): a whole number
// is range-checked, never wrapped or saturated; a real is finite and within
// its bound; the message is the config's, after the flag's name
// ("--periods: expected a whole number from 0 to 9223372036854775807, got
// '-5'"). A bad value throws CLI::ValidationError from App::parse, which the
// programs turn into exit status 2.
//
// Thread safety: the options write their targets during App::parse only.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/number_parse.hpp"

namespace aegsbfn::examples {

/// Reads `text` as a whole number in [lo, hi]; throws CLI::ValidationError naming `flag`.
template <class Int>
Int wholeNumberOfFlag(const std::string& flag, const std::string& text, Int lo, Int hi) {
  std::string why;
  const auto v = parseWholeNumber<Int>(text, lo, hi, why);
  if (!v) throw CLI::ValidationError(flag, why);
  return *v;
}

/// How a real option is bounded below.
enum class RealBound {
  Any,          ///< any finite number
  NonNegative,  ///< >= 0
  Positive,     ///< > 0
};

/// Reads `text` as a finite real within `bound`; throws CLI::ValidationError naming `flag`.
inline double realNumberOfFlag(const std::string& flag, const std::string& text, RealBound bound) {
  std::string why;
  const auto v = parseRealNumber(text, why);
  if (!v) throw CLI::ValidationError(flag, why);
  if (bound == RealBound::NonNegative && !(*v >= 0.0))
    throw CLI::ValidationError(flag, "expected a finite number >= 0, got '" + text + "'");
  if (bound == RealBound::Positive && !(*v > 0.0))
    throw CLI::ValidationError(flag, "expected a finite number > 0, got '" + text + "'");
  return *v;
}

namespace detail {
/// The number a flag's target holds: T for T and for std::optional<T>.
template <class T>
struct FlagNumber {
  using type = T;
  static constexpr bool optional = false;
};
template <class T>
struct FlagNumber<std::optional<T>> {
  using type = T;
  static constexpr bool optional = true;
};
/// --help shows a plain target's value as the default (an optional one has none).
template <class Target>
CLI::Option* showDefault(CLI::Option* o, const Target& target) {
  if constexpr (!FlagNumber<Target>::optional) {
    std::ostringstream shown;
    shown << target;
    o->default_str(shown.str());
  }
  return o;
}
}  // namespace detail

/// A whole-number option in [lo, hi] (default: the type's range) into an
/// Int or a std::optional<Int> (set only when the flag is given).
template <class Target, class Int = typename detail::FlagNumber<Target>::type>
CLI::Option* addWholeNumberOption(CLI::App& app, const std::string& name, Target& target,
                                  const std::string& help,
                                  std::type_identity_t<Int> lo = std::numeric_limits<Int>::min(),
                                  std::type_identity_t<Int> hi = std::numeric_limits<Int>::max()) {
  return detail::showDefault(app.add_option_function<std::string>(
                                 name,
                                 [&target, name, lo, hi](const std::string& text) {
                                   target = wholeNumberOfFlag<Int>(name, text, lo, hi);
                                 },
                                 help),
                             target);
}

/// A list of whole numbers in [lo, hi] (`count` values, or one or more when 0).
template <class Int>
CLI::Option* addWholeNumberListOption(CLI::App& app, const std::string& name,
                                      std::vector<Int>& target, const std::string& help,
                                      std::type_identity_t<Int> lo, std::type_identity_t<Int> hi,
                                      std::size_t count = 0) {
  CLI::Option* o = app.add_option_function<std::vector<std::string>>(
      name,
      [&target, name, lo, hi](const std::vector<std::string>& texts) {
        std::vector<Int> values;
        for (const std::string& t : texts)
          values.push_back(wholeNumberOfFlag<Int>(name, t, lo, hi));
        target = std::move(values);
      },
      help);
  if (count > 0) o->expected(static_cast<int>(count));
  return o;
}

/// A finite real option within `bound` into a double or a
/// std::optional<double> (set only when the flag is given).
template <class Target>
CLI::Option* addRealNumberOption(CLI::App& app, const std::string& name, Target& target,
                                 const std::string& help, RealBound bound = RealBound::Any) {
  static_assert(std::is_same_v<typename detail::FlagNumber<Target>::type, double>);
  return detail::showDefault(app.add_option_function<std::string>(
                                 name,
                                 [&target, name, bound](const std::string& text) {
                                   target = realNumberOfFlag(name, text, bound);
                                 },
                                 help),
                             target);
}

}  // namespace aegsbfn::examples
