// aegsbfn/network/detail/shifted_exp.hpp - the exponentials of the network's
// log-sum-exp (paper eq. 9): e_i = exp(x_i - shift) for shift = max_l x_l, so
// every argument is <= 0 and one is exactly 0.
//
// Why not Eigen's array().exp(): with the default x86-64 flags (SSE2 only)
// Eigen's vectorized exp for double emulates floor and ldexp and divides, and
// is no faster than calling std::exp once per unit. The kernel here is a
// plain loop over blocks of one cache line that g++ and clang vectorize at
// -O2 and -O3 with whatever instruction set the build enables (SSE2 by
// default, AVX2/AVX-512 under -march):
//
//   k = round(y / ln 2)          by adding and subtracting 1.5 * 2^p (p the
//                                mantissa width): the sum's last bits are k
//   r = y - k ln2_hi - k ln2_lo  Cody-Waite: k ln2_hi is exact, |r| <= ln2/2
//   exp(r) ~ 1 + r + r^2 q(r)    q a minimax polynomial (degree 9 for double,
//                                4 for float; coefficients fitted with a
//                                Remez exchange in 200-bit arithmetic)
//   exp(y) = 2^k exp(r)          k added to the exponent field of exp(r)
//
// This is valid while 2^k exp(r) is a normal number, i.e. y >= kMinArgument
// (-708 for double, -86.5 for float). Smaller arguments (results that are
// subnormal or 0, and -inf) are rare in the network - a unit whose squared
// M-scaled distance exceeds the nearest unit's by more than 1416 (double) or
// 173 (float) - and are recomputed by std::exp in a second pass, so they are
// as exact as std::exp. Accuracy over [kMinArgument, 0]: within 1.05 ulp of
// the exact exp for float and double (tests/network/test_shifted_exp.cpp
// checks it against long double over random and edge arguments and prints
// the largest error it saw: about 1.0 ulp, mostly the final rounding).
//
// The rounding trick needs IEEE round-to-nearest and no re-association of
// (a + c) - c; under -fassociative-math (which -ffast-math implies; the
// library refuses -ffast-math anyway, core/config.hpp) the kernel falls back
// to std::exp.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "aegsbfn/core/types.hpp"

namespace aegsbfn::detail {

template <class Scalar>
struct ShiftedExpTraits;

template <>
struct ShiftedExpTraits<double> {
  using Bits = std::uint64_t;
  static constexpr int kMantissaBits = 52;
  static constexpr double kLog2e = 0x1.71547652b82fep0;
  // ln 2 split so that k * kLn2Hi is exact for |k| < 2^11.
  static constexpr double kLn2Hi = 0x1.62e42fee00000p-1;
  static constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
  static constexpr double kRoundingShift = 0x1.8p52;
  static constexpr double kMinArgument = -708.0;

  /// q(r) = (exp(r) - 1 - r) / r^2 on |r| <= 0.3476, relative error of the
  /// resulting exp(r) 7.8e-18 (0.07 ulp) before rounding.
  static double polynomial(double r) {
    double q = 0x1.af63e447bdf9fp-26;
    q = q * r + 0x1.28b4a78fff6cep-22;
    q = q * r + 0x1.71ddf651682ccp-19;
    q = q * r + 0x1.a01993134e973p-16;
    q = q * r + 0x1.a01a01b02f10bp-13;
    q = q * r + 0x1.6c16c1863aa08p-10;
    q = q * r + 0x1.111111110f7bap-7;
    q = q * r + 0x1.55555555502f5p-5;
    q = q * r + 0x1.5555555555558p-3;
    return q * r + 0x1.0000000000009p-1;
  }
};

template <>
struct ShiftedExpTraits<float> {
  using Bits = std::uint32_t;
  static constexpr int kMantissaBits = 23;
  static constexpr float kLog2e = 0x1.715476p0f;
  // k * kLn2Hi is exact for |k| < 2^7.
  static constexpr float kLn2Hi = 0x1.62e4p-1f;
  static constexpr float kLn2Lo = 0x1.7f7d1cp-20f;
  static constexpr float kRoundingShift = 0x1.8p23f;
  static constexpr float kMinArgument = -86.5f;

  /// As for double, degree 4: relative error 4.3e-9 (0.07 ulp) before rounding.
  static float polynomial(float r) {
    float q = 0x1.6c353ap-10f;
    q = q * r + 0x1.1248b0p-7f;
    q = q * r + 0x1.55563cp-5f;
    q = q * r + 0x1.55547cp-3f;
    return q * r + 0x1.fffffep-2f;
  }
};

/// exp(y) for ShiftedExpTraits<Scalar>::kMinArgument <= y <= 0 (also correct
/// up to y ~ 700 / 88). Any other y, NaN included, gives an unspecified value
/// (no undefined behaviour: only floating-point and unsigned arithmetic).
template <class Scalar>
inline Scalar expInNormalRange(Scalar y) {
  using T = ShiftedExpTraits<Scalar>;
  using Bits = typename T::Bits;
  const Scalar shifted = y * T::kLog2e + T::kRoundingShift;
  const Scalar k = shifted - T::kRoundingShift;
  const Scalar r = (y - k * T::kLn2Hi) - k * T::kLn2Lo;
  const Scalar expR = Scalar(1) + (r + r * r * T::polynomial(r));
  // The low bits of `shifted` hold k (two's complement); those of the
  // rounding shift are zero, so shifting them into the exponent field adds k.
  return std::bit_cast<Scalar>(std::bit_cast<Bits>(expR) +
                               (std::bit_cast<Bits>(shifted) << T::kMantissaBits));
}

/// exp(y) for any y <= 0 (NaN gives NaN, -inf gives 0).
template <class Scalar>
inline Scalar expNonPositive(Scalar y) {
  return y >= ShiftedExpTraits<Scalar>::kMinArgument ? expInNormalRange(y) : std::exp(y);
}

/// Units per block: one cache line, a multiple of every vector width.
template <class Scalar>
inline constexpr Index kShiftedExpBlock = 64 / Index(sizeof(Scalar));

/// Sums v[0..n) in the kernel's fixed order: one partial sum per block lane,
/// then the lanes in order, then the tail.
template <class Scalar>
inline Scalar sumInLanes(const Scalar* v, Index n) {
  constexpr Index kBlock = kShiftedExpBlock<Scalar>;
  Scalar lane[kBlock] = {};
  Index i = 0;
  for (; i + kBlock <= n; i += kBlock)
    for (Index j = 0; j < kBlock; ++j) lane[j] += v[i + j];
  Scalar sum = Scalar(0);
  for (Index j = 0; j < kBlock; ++j) sum += lane[j];
  for (; i < n; ++i) sum += v[i];
  return sum;
}

/// out[i] = exp(x[i] - shift) for i < n; returns sum_i out[i] (summed as
/// sumInLanes does). Preconditions: shift finite and x[i] - shift <= 0 and
/// not NaN (shift = max_i x[i] ensures both when it is finite). x and out
/// must not overlap (they are declared __restrict, which lets the compiler
/// vectorize without a run-time overlap check).
template <class Scalar>
inline Scalar shiftedExpSum(const Scalar* __restrict x, Scalar shift, Scalar* __restrict out,
                            Index n) {
#if defined(__ASSOCIATIVE_MATH__) || defined(__FAST_MATH__)
  for (Index i = 0; i < n; ++i) out[i] = std::exp(x[i] - shift);
  return sumInLanes(out, n);
#else
  using T = ShiftedExpTraits<Scalar>;
  constexpr Index kBlock = kShiftedExpBlock<Scalar>;
  // Per lane: the partial sum and the smallest argument seen. The block loop
  // has a constant trip count and no branch, so it vectorizes.
  Scalar lane[kBlock] = {};
  Scalar lowest[kBlock];
  for (Index j = 0; j < kBlock; ++j) lowest[j] = Scalar(0);
  Index i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    for (Index j = 0; j < kBlock; ++j) {
      const Scalar y = x[i + j] - shift;
      const Scalar e = expInNormalRange(y);
      out[i + j] = e;
      lane[j] += e;
      lowest[j] = y < lowest[j] ? y : lowest[j];
    }
  }
  Scalar sum = Scalar(0);
  bool allNormal = true;
  for (Index j = 0; j < kBlock; ++j) {
    sum += lane[j];
    allNormal = allNormal && lowest[j] >= T::kMinArgument;
  }
  for (; i < n; ++i) {
    const Scalar y = x[i] - shift;
    out[i] = expInNormalRange(y);
    sum += out[i];
    allNormal = allNormal && y >= T::kMinArgument;
  }
  if (allNormal) return sum;
  for (i = 0; i < n; ++i) {
    const Scalar y = x[i] - shift;
    if (!(y >= T::kMinArgument)) out[i] = std::exp(y);
  }
  return sumInLanes(out, n);
#endif
}

}  // namespace aegsbfn::detail
