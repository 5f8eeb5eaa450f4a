// golden_models.hpp - the models stored in tests/data/checkpoints/ and the
// seeded states their expected outputs are computed at (shared by the
// generator make_golden_checkpoints.cpp and test_golden_checkpoint.cpp).
#pragma once

#include <vector>

#include "io_test_support.hpp"

namespace aegsbfn::test::golden {

using NetD = GaussianSoftmaxNetwork<3, 2, double>;
using NetF = GaussianSoftmaxNetwork<Dynamic, Dynamic, float>;

template <class Net>
Net makeNetwork(Index stateDim) {
  return makeRandomNetwork<Net>(stateDim, 2, 6, 2024);
}

/// 100 states, uniform in [-1.5, 1.5]^stateDim, seed 77.
inline std::vector<std::vector<double>> states(Index stateDim) {
  RandomStream rng(77);
  std::vector<std::vector<double>> out(100, std::vector<double>(std::size_t(stateDim)));
  for (auto& s : out)
    for (auto& x : s) x = rng.uniform(-1.5, 1.5);
  return out;
}

}  // namespace aegsbfn::test::golden
