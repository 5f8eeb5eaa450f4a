// aegsbfn/core/error.hpp - helpers for the messages of boundary errors.
//
// Public boundaries throw std::invalid_argument (bad argument) or
// std::runtime_error (bad file, failed I/O) whose message names the thing
// checked, what was expected and what came. These helpers keep the wording
// uniform; <format> is not available in g++ 12.
#pragma once

#include <cmath>
#include <cstddef>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "aegsbfn/core/config.hpp"

namespace aegsbfn {

/// Concatenates streamable parts into one string: concat("got ", 7) == "got 7".
template <class... Parts>
[[nodiscard]] std::string concat(Parts&&... parts) {
  std::ostringstream out;
  out.precision(17);
  (out << ... << std::forward<Parts>(parts));
  return out.str();
}

/// Throws std::invalid_argument("<where>: <what>").
template <class... Parts>
[[noreturn]] void throwInvalidArgument(std::string_view where, Parts&&... what) {
  throw std::invalid_argument(concat(where, ": ", std::forward<Parts>(what)...));
}

/// Collects several validation problems so that one message reports them all
/// (parameter structs are validated once, at construction).
class ProblemList {
 public:
  explicit ProblemList(std::string where) : where_(std::move(where)) {}

  template <class... Parts>
  void add(Parts&&... parts) {
    if (!problems_.empty()) problems_ += "; ";
    problems_ += concat(std::forward<Parts>(parts)...);
  }

  /// Adds a problem unless lo < value (strict) and value is finite.
  template <class T>
  void requirePositive(std::string_view name, T value) {
    if (!(std::isfinite(static_cast<double>(value)) && value > T(0)))
      add(name, " must be finite and > 0, got ", value);
  }

  /// Adds a problem unless lo <= value <= hi.
  template <class T>
  void requireInRange(std::string_view name, T value, T lo, T hi) {
    if (!(value >= lo && value <= hi)) add(name, " must be in [", lo, ", ", hi, "], got ", value);
  }

  /// Adds a problem unless value is finite.
  template <class T>
  void requireFinite(std::string_view name, T value) {
    if (!std::isfinite(static_cast<double>(value))) add(name, " must be finite, got ", value);
  }

  /// Adds a problem unless value is finite and >= 0.
  template <class T>
  void requireNonNegative(std::string_view name, T value) {
    if (!(std::isfinite(static_cast<double>(value)) && value >= T(0)))
      add(name, " must be finite and >= 0, got ", value);
  }

  /// Adds a problem for each element of values that is not finite.
  template <class Range>
  void requireAllFinite(std::string_view name, const Range& values) {
    for (const auto& v : values) requireFinite(name, v);
  }

  /// Adds a problem unless values holds n elements; `what` names them, e.g.
  /// "angles (hip, knee, ankle)".
  template <class Range>
  void requireSize(std::string_view name, const Range& values, std::size_t n,
                   std::string_view what) {
    if (std::size(values) != n) add(name, " must hold ", n, ' ', what, ", got ", std::size(values));
  }

  [[nodiscard]] bool empty() const noexcept { return problems_.empty(); }

  /// Throws std::invalid_argument listing every problem, if there is any.
  void throwIfAny() const {
    if (!problems_.empty()) throw std::invalid_argument(where_ + ": " + problems_);
  }

 private:
  std::string where_;
  std::string problems_;
};

}  // namespace aegsbfn
