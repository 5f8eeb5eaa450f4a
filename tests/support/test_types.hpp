// test_types.hpp - the shared list of template instantiations for the tests.
//
// Every network/growth test runs over StateDim in {1, 2, 8, 20, Dynamic} x
// {float, double}. A Config carries the compile-time state dimension, the
// runtime one (used when the compile-time one is Dynamic) and the scalar.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <tuple>

#include "aegsbfn/core/types.hpp"

namespace aegsbfn::test {

template <int StateDimT, class ScalarT, int RuntimeDim = (StateDimT > 0 ? StateDimT : 5)>
struct Config {
  static constexpr int StateDim = StateDimT;
  static constexpr Index runtimeStateDim = RuntimeDim;
  using Scalar = ScalarT;
};

/// Tolerances per scalar type.
template <class Scalar>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double relative = 1e-12;
  static constexpr double absolute = 1e-12;
  static constexpr double finiteDifference = 1e-6;
};
template <>
struct Tolerance<float> {
  static constexpr double relative = 2e-5;
  static constexpr double absolute = 2e-5;
  static constexpr double finiteDifference = 2e-2;
};

using AllConfigs =
    std::tuple<Config<1, float>, Config<1, double>, Config<2, float>, Config<2, double>,
               Config<8, float>, Config<8, double>, Config<20, float>, Config<20, double>,
               Config<Dynamic, float>, Config<Dynamic, double>>;

/// The seed for a random test: AEGSBFN_TEST_SEED from the environment if
/// set, else the given default. Printed, so a failure can be replayed.
inline std::uint64_t testSeed(std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* env = std::getenv("AEGSBFN_TEST_SEED")) seed = std::stoull(env);
  std::cout << "[seed " << seed << " (set AEGSBFN_TEST_SEED to replay)]\n";
  return seed;
}

}  // namespace aegsbfn::test
