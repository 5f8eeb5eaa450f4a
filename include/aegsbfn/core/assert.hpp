// aegsbfn/core/assert.hpp - invariant checks for the step loop.
//
// AEGSBFN_ASSERT(cond, msg) checks a per-step invariant (an internal logic
// error, never bad user input: bad input at a public boundary throws). It is
// active unless NDEBUG is defined, or always when AEGSBFN_ENABLE_ASSERTS is
// defined; a failure prints the condition, message, file and line to stderr
// and aborts. A program that wants its own handling (throw, log, count)
// defines AEGSBFN_ASSERT(cond, msg) before including any aegsbfn header; the
// library then uses that definition as it is.
#pragma once

#include <cstdio>
#include <cstdlib>

#include "aegsbfn/core/config.hpp"

namespace aegsbfn::detail {

[[noreturn]] inline void assertionFailed(const char* condition, const char* message,
                                         const char* file, int line) noexcept {
  std::fprintf(stderr, "aegsbfn: assertion '%s' failed at %s:%d: %s\n", condition, file, line,
               message);
  std::abort();
}

}  // namespace aegsbfn::detail

#ifndef AEGSBFN_ASSERT
#if !defined(NDEBUG) || defined(AEGSBFN_ENABLE_ASSERTS)
#define AEGSBFN_ASSERT(cond, msg) \
  ((cond) ? static_cast<void>(0)  \
          : ::aegsbfn::detail::assertionFailed(#cond, msg, __FILE__, __LINE__))
#else
#define AEGSBFN_ASSERT(cond, msg) static_cast<void>(0)
#endif
#endif  // AEGSBFN_ASSERT
