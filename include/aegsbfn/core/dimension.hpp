// aegsbfn/core/dimension.hpp - a size that costs nothing when it is fixed.
//
// Dimension<N> stores a runtime size only when N == Dynamic (the idea of
// Eigen's variable_if_dynamic). A runtime size given for a fixed N is checked,
// never ignored: Dimension<8>(7, "state") throws.
#pragma once

#include <string_view>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// A dimension known at compile time (N > 0) or at run time (N == Dynamic).
/// @tparam N the compile-time size, or Dynamic.
template <int N>
class Dimension {
  static_assert(N > 0, "Dimension<N>: N must be positive or aegsbfn::Dynamic");

 public:
  static constexpr int AtCompileTime = N;

  constexpr Dimension() noexcept = default;

  /// @param n requested size; must equal N.
  /// @param what name used in the error message, e.g. "state dimension".
  Dimension(Index n, std::string_view what) {
    if (n != N) throwInvalidArgument(what, "expected ", N, ", got ", n);
  }

  [[nodiscard]] static constexpr Index value() noexcept { return N; }
};

template <>
class Dimension<Dynamic> {
 public:
  static constexpr int AtCompileTime = Dynamic;

  /// @param n the size; must be positive.
  /// @param what name used in the error message.
  Dimension(Index n, std::string_view what) : value_(n) {
    if (n <= 0) throwInvalidArgument(what, "expected a positive size, got ", n);
  }

  [[nodiscard]] Index value() const noexcept { return value_; }

 private:
  Index value_;
};

}  // namespace aegsbfn
