// network_test_support.hpp - random networks and a brute-force oracle for the
// network and growth tests.
//
// The oracle recomputes eqs. 8-9 and the output with a naive loop in long
// double, straight from the definitions: d = M (s - c_i) (no pre-scaled
// centres), log a_i = -1/2 |d|^2, b by a max-shifted sum.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"
#include "test_types.hpp"

namespace aegsbfn::test {

inline constexpr int kOutDim = 3;

template <class Cfg>
using NetworkFor = GaussianSoftmaxNetwork<Cfg::StateDim, kOutDim, typename Cfg::Scalar>;

/// Uniform random vector of n entries in [lo, hi).
template <class Scalar>
VectorX<Scalar> randomVector(RandomStream& rng, Index n, double lo, double hi) {
  VectorX<Scalar> v(n);
  for (Index k = 0; k < n; ++k) v(k) = Scalar(rng.uniform(lo, hi));
  return v;
}

/// A random shape matrix: diagonal entries in [0.5, 2), and for a full M
/// off-diagonal entries in [-0.3, 0.3) (diagonally dominant enough to stay
/// invertible for the dimensions used here).
template <int StateDim, class Scalar>
ShapeMatrix<StateDim, Scalar> randomShape(RandomStream& rng, Index n, bool full) {
  const VectorX<Scalar> diag = randomVector<Scalar>(rng, n, 0.5, 2.0);
  if (!full) return ShapeMatrix<StateDim, Scalar>::diagonal(diag);
  MatrixX<Scalar> m(n, n);
  for (Index r = 0; r < n; ++r)
    for (Index c = 0; c < n; ++c) m(r, c) = r == c ? diag(r) : Scalar(rng.uniform(-0.3, 0.3));
  return ShapeMatrix<StateDim, Scalar>::full(m);
}

/// A network with `units` random centres in [-1, 1)^n and random weights.
template <class Net>
Net randomNetwork(RandomStream& rng, Index n, Index units, bool fullShape,
                  typename Net::Params params = {}) {
  using Scalar = typename Net::ScalarType;
  Net net(randomShape<Net::StateDimAtCompileTime, Scalar>(rng, n, fullShape), kOutDim, params);
  for (Index i = 0; i < units; ++i) {
    const auto index = net.addUnit(randomVector<Scalar>(rng, n, -1.0, 1.0));
    for (Index j = 0; j < kOutDim; ++j) net.weights (*index)(j) = Scalar(rng.uniform(-2.0, 2.0));
  }
  return net;
}

struct Oracle {
  std::vector<long double> logA, a, b, y;
  long double maxLogA = -std::numeric_limits<long double>::infinity();
  Index nearest = -1;
  /// Per unit: a scale for the rounding error of log a_i in Scalar,
  /// 1 + |M s|^2 + |M c_i|^2 (the pre-scaled difference M s - M c_i loses
  /// absolute accuracy in proportion to these magnitudes).
  std::vector<long double> logScale;
};

template <class Net, class Derived>
Oracle oracle(const Net& net, const Eigen::MatrixBase<Derived>& s) {
  using L = long double;
  const Index n = net.stateDim();
  const Index units = net.units();
  const auto& m = net.shape().matrix();
  Oracle o;
  std::vector<L> ms(n, 0.0L);
  L msNorm = 0.0L;
  for (Index r = 0; r < n; ++r) {
    for (Index c = 0; c < n; ++c) ms[r] += L(m(r, c)) * L(s(c));
    msNorm += ms[r] * ms[r];
  }
  for (Index i = 0; i < units; ++i) {
    L sq = 0.0L, mcNorm = 0.0L;
    for (Index r = 0; r < n; ++r) {
      L d = 0.0L, mc = 0.0L;
      for (Index c = 0; c < n; ++c) {
        d += L(m(r, c)) * (L(s(c)) - L(net.centre(i)(c)));
        mc += L(m(r, c)) * L(net.centre(i)(c));
      }
      sq += d * d;
      mcNorm += mc * mc;
    }
    o.logA.push_back(-0.5L * sq);
    o.logScale.push_back(1.0L + msNorm + mcNorm);
    if (o.logA.back() > o.maxLogA) {
      o.maxLogA = o.logA.back();
      o.nearest = i;
    }
  }
  L sum = 0.0L;
  for (Index i = 0; i < units; ++i) {
    o.a.push_back(std::exp(o.logA[i]));
    o.b.push_back(std::exp(o.logA[i] - o.maxLogA));
    sum += o.b.back();
  }
  for (auto& bi : o.b) bi /= sum;
  for (Index j = 0; j < net.outDim(); ++j) {
    L yj = 0.0L;
    for (Index i = 0; i < units; ++i) yj += L(net.weights(i)(j)) * o.b[i];
    o.y.push_back(yj);
  }
  return o;
}

}  // namespace aegsbfn::test
