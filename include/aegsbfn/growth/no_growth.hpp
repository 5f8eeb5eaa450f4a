// aegsbfn/growth/no_growth.hpp - the do-nothing growth policy: the network
// keeps the units it was given. Copy this file to write your own policy.
//
// placeGrid() fills a network with a regular grid of centres, the classic
// fixed basis to compare growing networks against.
#pragma once

#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

class NoGrowth {
 public:
  template <class Net>
  void beginTrial(Net& /*net*/) noexcept {}

  template <class Net, class Derived>
  GrowthEvent afterStep(Net& /*net*/, const Eigen::MatrixBase<Derived>& /*state*/,
                        const typename Net::Workspace& /*ws*/,
                        typename Net::ScalarType /*h*/) noexcept {
    return {};
  }

  [[nodiscard]] GrowthCounters counters() const noexcept { return {}; }
};

static_assert(GrowthPolicyFor<NoGrowth, GaussianSoftmaxNetwork<2, 1>>);

/// Adds units on a regular grid: counts[k] points along dimension k, evenly
/// spaced from lower[k] to upper[k] inclusive (a single point sits at the
/// middle; both bounds are hit exactly), the first dimension varying fastest.
/// The bounds are deduced from the network's Scalar, so any Eigen vector
/// converts. Throws std::invalid_argument, adding nothing, on mismatched
/// sizes, a count < 1, non-finite bounds, lower > upper, or a grid larger
/// than the network's maxUnits.
/// @return the number of units added.
template <int StateDim, int OutDim, class Scalar>
Index placeGrid(GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>& net,
                const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& lower,
                const Eigen::Ref<const VectorX<std::type_identity_t<Scalar>>>& upper,
                const std::vector<Index>& counts) {
  const Index n = net.stateDim();
  if (lower.size() != n || upper.size() != n || Index(counts.size()) != n)
    throwInvalidArgument("placeGrid", "expected ", n, " bounds and counts, got ", lower.size(),
                         ", ", upper.size(), " and ", counts.size());
  double total = 1.0;
  for (Index k = 0; k < n; ++k) {
    if (counts[k] < 1)
      throwInvalidArgument("placeGrid", "counts[", k, "] must be >= 1, got ", counts[k]);
    if (!(std::isfinite(lower(k)) && std::isfinite(upper(k))))
      throwInvalidArgument("placeGrid", "bounds must be finite, got lower[", k, "] = ", lower(k),
                           " and upper[", k, "] = ", upper(k));
    if (!(lower(k) <= upper(k)))
      throwInvalidArgument("placeGrid", "lower[", k, "] = ", lower(k), " exceeds upper[", k,
                           "] = ", upper(k));
    total *= double(counts[k]);
  }
  if (total + double(net.units()) > double(net.params().maxUnits))
    throwInvalidArgument("placeGrid", "a grid of ", total,
                         " units exceeds maxUnits = ", net.params().maxUnits);
  std::vector<Index> digit(n, 0);
  typename GaussianSoftmaxNetwork<StateDim, OutDim, Scalar>::StateVector c(n);
  for (Index added = 0; added < Index(total); ++added) {
    for (Index k = 0; k < n; ++k)
      c(k) = counts[k] == 1 ? (lower(k) + upper(k)) / 2
             : digit[k] == counts[k] - 1
                 ? upper(k)  // lower + (upper - lower) may miss it
                 : lower(k) + (upper(k) - lower(k)) * Scalar(digit[k]) / Scalar(counts[k] - 1);
    net.addUnit(c);
    for (Index k = 0; k < n; ++k) {  // odometer increment
      if (++digit[k] < counts[k]) break;
      digit[k] = 0;
    }
  }
  return Index(total);
}

}  // namespace aegsbfn
