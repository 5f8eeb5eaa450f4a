// examples/classic/python_math.hpp - the few Python/NumPy operations whose
// last bit the Gymnasium tasks depend on, computed as CPython and NumPy 1.x
// compute them on the same C library.
//
// `x ** 2` in Python (a float) and in NumPy (a float64 scalar) is the C
// library's pow(x, 2.0), not x * x: glibc's pow is accurate to 0.52 ulp but
// not correctly rounded, and on Debian 12's glibc 2.36 it differs from the
// correctly rounded x * x in the last bit for about 1 double in 1200 (measured
// over 2e8 uniform doubles in [-8, 8): 169 305 differ). A compiler replaces
// pow(x, 2.0) by x * x when it sees the constant exponent, so the exponent is
// read through a volatile and the call reaches the C library at run time.
//
// Thread safety: pure functions.
#pragma once

#include <cmath>

namespace aegsbfn::examples {

/// Python's `x ** 2` (and `math.pow(x, 2)`): the C library's pow(x, 2.0).
[[nodiscard]] inline double pythonSquare(double x) noexcept {
  static const volatile double two = 2.0;
  return std::pow(x, two);
}

}  // namespace aegsbfn::examples
