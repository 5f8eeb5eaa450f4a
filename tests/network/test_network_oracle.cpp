// Oracle checks of GaussianSoftmaxNetwork::evaluate (paper eqs. 8-9) over the
// shared instantiation list, against the naive long-double loop.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "network_test_support.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;

namespace {

template <class Scalar>
double eps() {
  return double(std::numeric_limits<Scalar>::epsilon());
}

/// Checks every quantity of ws against the oracle for state s.
template <class Net, class Derived>
void checkAgainstOracle(const Net& net, const Eigen::MatrixBase<Derived>& s,
                        const typename Net::Workspace& ws) {
  using Scalar = typename Net::ScalarType;
  const Oracle o = oracle(net, s);
  const double tol = Tolerance<Scalar>::relative;
  REQUIRE(ws.units() == net.units());
  REQUIRE(ws.generation() == net.generation());
  REQUIRE(ws.nearestUnit() == o.nearest);
  if (net.units() == 0) {
    CHECK(ws.maxLogActivation() == -std::numeric_limits<Scalar>::infinity());
    CHECK(ws.output().isZero(0));
    return;
  }
  CHECK(std::abs(double(ws.maxLogActivation()) - double(o.maxLogA)) <=
        tol * double(o.logScale[o.nearest]));
  double bSum = 0.0;
  for (Index i = 0; i < net.units(); ++i) {
    INFO("unit " << i);
    const double logTol = tol * double(o.logScale[i]);
    CHECK(std::abs(double(ws.logActivations()(i)) - double(o.logA[i])) <= logTol);
    // a_i = exp(log a_i): the absolute error of log a_i becomes a relative one.
    CHECK(std::abs(double(ws.activations()(i)) - double(o.a[i])) <=
          (2 * logTol + 4 * eps<Scalar>()) * double(o.a[i]) +
              double(std::numeric_limits<Scalar>::denorm_min()));
    // b_i depends on every log a_l through the sum: twice the worst error.
    const double worst = tol * double(*std::max_element(o.logScale.begin(), o.logScale.end()));
    CHECK(std::abs(double(ws.basis()(i)) - double(o.b[i])) <=
          (4 * worst + 4 * eps<Scalar>() * double(net.units())) * double(o.b[i]) +
              double(std::numeric_limits<Scalar>::denorm_min()));
    bSum += double(ws.basis()(i));
  }
  CHECK(std::abs(bSum - 1.0) <= Tolerance<Scalar>::absolute);
  for (Index j = 0; j < net.outDim(); ++j) {
    double scale = 0.0;
    for (Index i = 0; i < net.units(); ++i)
      scale += std::abs(double(net.weights(i)(j))) * double(o.b[i]);
    const double worst = tol * double(*std::max_element(o.logScale.begin(), o.logScale.end()));
    CHECK(std::abs(double(ws.output()(j)) - double(o.y[j])) <=
          (4 * worst + 4 * eps<Scalar>() * double(net.units())) * scale + 1e-30);
  }
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("evaluate matches the naive long-double oracle", "[network][oracle]",
                        AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0001));
  for (int trial = 0; trial < 40; ++trial) {
    const bool full = trial % 2 == 1;
    // Unit counts cover the empty network, single units, and more than one
    // block of the distance kernel (8 doubles / 16 floats) plus a tail.
    const Index units = trial < 2 ? 0 : trial < 4 ? 1 : Index(rng.below(45)) + 2;
    INFO("trial " << trial << ", units " << units << (full ? ", full M" : ", diagonal M"));
    Net net = randomNetwork<Net>(rng, n, units, full);
    auto ws = net.makeWorkspace();
    for (int k = 0; k < 5; ++k) {
      const VectorX<Scalar> s = randomVector<Scalar>(rng, n, -1.5, 1.5);
      net.evaluate(s, ws);
      checkAgainstOracle(net, s, ws);
    }
    if (units > 0) {  // a state sitting exactly on a centre
      const VectorX<Scalar> s = net.centre(units / 2);
      net.evaluate(s, ws);
      checkAgainstOracle(net, s, ws);
      if (!full) {  // M s and M c_i round identically only for a diagonal M
        CHECK(ws.maxLogActivation() == Scalar(0));
        CHECK(ws.maxActivation() == Scalar(1));
      }
    }
  }
}

TEMPLATE_LIST_TEST_CASE("far from every centre b stays finite and the nearest unit takes it",
                        "[network][L1]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0002));
  // For float the sum and the nearest weight are held to float's tolerance;
  // for double to 1e-12 (docs/network.md).
  const double tol = std::is_same_v<Scalar, double> ? 1e-12 : Tolerance<float>::absolute;
  for (int trial = 0; trial < 20; ++trial) {
    const bool full = trial % 2 == 1;
    const Index units = Index(rng.below(40)) + 1;
    INFO("trial " << trial << ", units " << units);
    Net net(randomShape<TestType::StateDim, Scalar>(rng, n, full), kOutDim);
    const MatrixX<Scalar> m = net.shape().matrix();
    const MatrixX<Scalar> mInv = m.inverse();
    // Work in M-scaled coordinates z = M c. The state sits at distance 1e3
    // from z_0 along the unit direction u; every other centre is moved so
    // that u.z_j <= u.z_0 - 0.05, which makes it at least 100 further in
    // squared distance, so b_0 >= 1 - N exp(-50).
    VectorX<Scalar> u = randomVector<Scalar>(rng, n, -1.0, 1.0);
    u /= u.norm();
    const VectorX<Scalar> z0 = randomVector<Scalar>(rng, n, -1.0, 1.0);
    net.addUnit(mInv * z0);
    for (Index i = 1; i < units; ++i) {
      VectorX<Scalar> z = randomVector<Scalar>(rng, n, -1.0, 1.0);
      const Scalar excess = u.dot(z) - u.dot(z0) + Scalar(0.05);
      if (excess > 0) z -= excess * u;
      const auto index = net.addUnit(mInv * z);
      for (Index j = 0; j < kOutDim; ++j) net.weights (*index)(j) = Scalar(rng.uniform(-2, 2));
    }
    net.weights(0) << Scalar(1), Scalar(-2), Scalar(3);
    const VectorX<Scalar> s = mInv * (z0 + Scalar(1e3) * u);
    auto ws = net.makeWorkspace();
    net.evaluate(s, ws);
    // Every a_i underflows (log a_i ~ -5e5), yet nothing is NaN.
    CHECK(ws.activations().isZero(0));
    CHECK(ws.logActivations().allFinite());
    CHECK(std::isfinite(ws.maxLogActivation()));
    CHECK(ws.maxActivation() == Scalar(0));
    REQUIRE(ws.basis().allFinite());
    CHECK(std::abs(double(ws.basis().sum()) - 1.0) <= tol);
    CHECK(ws.nearestUnit() == 0);
    CHECK(double(ws.basis()(0)) >= 1.0 - tol);
    CHECK((ws.basis().array() >= Scalar(0)).all());
    // The output is the nearest unit's weights, as the normalized formula says.
    REQUIRE(ws.output().allFinite());
    CHECK(std::abs(double(ws.output()(2)) - 3.0) <=
          3 * tol + 1e-3 * double(!std::is_same_v<Scalar, double>));
    // The oracle agrees on log a_0 ~ -5e5 (relative accuracy).
    const Oracle o = oracle(net, s);
    CHECK(std::abs(double(ws.maxLogActivation()) - double(o.maxLogA)) <=
          1e3 * eps<Scalar>() * std::abs(double(o.maxLogA)));
  }
}

TEMPLATE_LIST_TEST_CASE("the output's derivative with respect to the weights is b",
                        "[network][gradient]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0003));
  Net net = randomNetwork<Net>(rng, n, 11, false);
  const VectorX<Scalar> s = randomVector<Scalar>(rng, n, -1.0, 1.0);
  auto ws = net.makeWorkspace();
  net.evaluate(s, ws);
  const Scalar h = std::is_same_v<Scalar, double> ? Scalar(1e-4) : Scalar(1e-2);
  for (Index i = 0; i < net.units(); ++i) {
    for (Index j = 0; j < kOutDim; ++j) {
      INFO("weight (" << i << ", " << j << ")");
      const Scalar w = net.weights(i)(j);
      net.weights(i)(j) = w + h;
      net.recomputeOutput(ws);
      const typename Net::OutputVector plus = ws.output();
      net.weights(i)(j) = w - h;
      net.recomputeOutput(ws);
      const typename Net::OutputVector minus = ws.output();
      net.weights(i)(j) = w;
      for (Index k = 0; k < kOutDim; ++k) {
        const double fd = (double(plus(k)) - double(minus(k))) / (2 * double(h));
        const double expected = k == j ? double(ws.basis()(i)) : 0.0;
        CHECK(std::abs(fd - expected) <= Tolerance<Scalar>::finiteDifference);
      }
    }
  }
}

TEMPLATE_LIST_TEST_CASE("recomputeOutput after a weight change equals a fresh evaluate",
                        "[network]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0004));
  Net net = randomNetwork<Net>(rng, n, 23, true);
  const VectorX<Scalar> s = randomVector<Scalar>(rng, n, -1.0, 1.0);
  auto ws = net.makeWorkspace();
  auto fresh = net.makeWorkspace();
  net.evaluate(s, ws);
  for (int round = 0; round < 5; ++round) {
    for (Index i = 0; i < net.units(); ++i)
      for (Index j = 0; j < kOutDim; ++j) net.weights(i)(j) += Scalar(rng.uniform(-0.5, 0.5));
    net.recomputeOutput(ws);
    net.evaluate(s, fresh);
    CHECK(ws.output() == fresh.output());  // the same operations on the same b
    CHECK(net(s) == fresh.output());
  }
}

TEST_CASE("an empty network outputs zero and reports no nearest unit", "[network]") {
  GaussianSoftmaxNetwork<2, 3> net(ShapeMatrix<2>::uniform(2, 1.0));
  auto ws = net.makeWorkspace();
  net.evaluate(Eigen::Vector2d(0.3, -0.2), ws);
  CHECK(ws.units() == 0);
  CHECK(ws.nearestUnit() == -1);
  CHECK(ws.maxActivation() == 0.0);
  CHECK(ws.output().isZero(0));
  net.recomputeOutput(ws);
  CHECK(ws.output().isZero(0));
}

TEST_CASE("Dynamic output dimension evaluates like the fixed one", "[network]") {
  RandomStream rng(testSeed(0x5eed0005));
  const auto shape = randomShape<4, double>(rng, 4, true);
  GaussianSoftmaxNetwork<4, 3> fixed(shape);
  GaussianSoftmaxNetwork<4, Dynamic> dynamic(shape, 3);
  for (int i = 0; i < 9; ++i) {
    const VectorX<double> c = randomVector<double>(rng, 4, -1, 1);
    const Eigen::Vector3d w = randomVector<double>(rng, 3, -1, 1);
    fixed.weights(*fixed.addUnit(c)) = w.transpose();
    dynamic.weights(*dynamic.addUnit(c)) = w.transpose();
  }
  const Eigen::Vector4d s = randomVector<double>(rng, 4, -1, 1);
  const Eigen::VectorXd a = fixed(s);
  const Eigen::VectorXd b = dynamic(s);
  CHECK((a - b).norm() <= 1e-14);
}
