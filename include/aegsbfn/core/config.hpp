// aegsbfn/core/config.hpp - build-configuration guards shared by every header.
//
// The library relies on IEEE semantics: it detects NaN and Inf in states,
// rewards, TD errors and commands, and its log-sum-exp relies on exp(-inf) = 0.
// -ffast-math (or -ffinite-math-only) lets the compiler assume no NaN/Inf
// exists and silently deletes those checks, so it is refused here.
#pragma once

#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#error \
"aegsbfn: compiled with -ffast-math/-ffinite-math-only. The library's NaN/Inf checks (states, \
rewards, TD errors, hardware commands) would be removed by the compiler. Build without \
-ffinite-math-only."
#endif

#if __cplusplus < 202002L
#error "aegsbfn requires C++20 (concepts); compile with -std=c++20 or later."
#endif
