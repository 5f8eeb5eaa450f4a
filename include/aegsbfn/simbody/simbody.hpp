// aegsbfn/simbody/simbody.hpp - the one place the project includes Simbody.
//
// Include this header instead of "Simbody.h". It works around two problems
// of Debian's Simbody 3.7 (docs/simulation.md):
//  * C++20 reversed comparison candidates make `a == b` ambiguous for SimTK's
//    index types (operator==(int) plus an implicit conversion to int;
//    simbody issue #710, fixed upstream after 3.7). An exact-match
//    operator== for every SimTK index type wins overload resolution.
//  * The Debian libraries were built without NDEBUG, and SimTK's State has
//    NDEBUG-dependent members; a translation unit compiled with NDEBUG
//    therefore disagrees with the library about object layout and crashes.
//    The aegsbfn::simbody target passes -UNDEBUG; this check catches builds
//    that bypass the target.
//  * clang 14 with libstdc++ 12 in C++20 mode instantiates std::vector's
//    (now constexpr) members inside SimTK::MultibodyGraphMaker's class body,
//    where its element types are still incomplete, and fails. The project
//    does not use that class, so under clang its header is skipped by
//    defining its include guard.
#pragma once

#include "aegsbfn/core/config.hpp"

#ifdef NDEBUG
#error \
"aegsbfn/simbody: NDEBUG is defined, but Debian's Simbody 3.7 was built without it and its State \
layout depends on it. Link aegsbfn::simbody (which adds -UNDEBUG) or compile this file with \
-UNDEBUG."
#endif

#include "SimTKcommon/internal/common.h"

#if __cplusplus > 201703L
#include <concepts>
namespace SimTK {
template <class T>
concept SimTKIndexType = requires(const T& t) {
  { t.isValidExtended() } -> std::same_as<bool>;
  { T::Invalid() } -> std::same_as<const T&>;
};
template <SimTKIndexType T>
constexpr bool operator==(const T& a, const T& b) noexcept {
  return int(a) == int(b);
}
}  // namespace SimTK
#endif

#if defined(__clang__) && __clang_major__ < 15 && __cplusplus > 201703L
#define SimTK_SIMMATH_MULTIBODY_GRAPH_MAKER_H_
#endif

#include "Simbody.h"
