// NoGrowth and placeGrid: the fixed-basis policy and its regular grid.
#include <catch2/catch.hpp>

#include <limits>
#include <vector>

#include "../network/network_test_support.hpp"
#include "aegsbfn/growth/no_growth.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;
using Catch::Matchers::Message;

TEST_CASE("placeGrid puts the points exactly where specified, first dimension fastest",
          "[growth][grid]") {
  GaussianSoftmaxNetwork<2, 1> net(ShapeMatrix<2>::uniform(2, 1.0));
  const Index added = placeGrid(net, Eigen::Vector2d(0.0, -1.0), Eigen::Vector2d(1.0, 1.0), {3, 2});
  REQUIRE(added == 6);
  REQUIRE(net.units() == 6);
  const double expected[6][2] = {{0, -1}, {0.5, -1}, {1, -1}, {0, 1}, {0.5, 1}, {1, 1}};
  for (Index i = 0; i < 6; ++i) {
    INFO("unit " << i);
    CHECK(net.centre(i)(0) == expected[i][0]);
    CHECK(net.centre(i)(1) == expected[i][1]);
    CHECK(net.weights(i).isZero(0));
  }
}

TEST_CASE("placeGrid: a count of 1 sits at the middle, units already present are kept",
          "[growth][grid]") {
  GaussianSoftmaxNetwork<Dynamic, 2, float> net(ShapeMatrix<Dynamic, float>::uniform(3, 1.0f), 2);
  net.addUnit(Eigen::Vector3f(9, 9, 9));
  Eigen::VectorXf lower(3), upper(3);
  lower << -2, 0, 4;
  upper << 2, 3, 4;
  REQUIRE(placeGrid(net, lower, upper, {1, 4, 1}) == 4);
  REQUIRE(net.units() == 5);
  CHECK(net.centre(0) == Eigen::Vector3f(9, 9, 9));
  for (Index i = 0; i < 4; ++i) {
    CHECK(net.centre(1 + i)(0) == 0.0f);
    CHECK(net.centre(1 + i)(1) == float(i));  // 0, 1, 2, 3: spacing (3 - 0) / 3
    CHECK(net.centre(1 + i)(2) == 4.0f);
  }
}

TEST_CASE("placeGrid on the stand-up state: 2^8 units with both bounds hit exactly",
          "[growth][grid]") {
  GaussianSoftmaxNetwork<8, 3> net(ShapeMatrix<8>::uniform(8, 1.0));
  const Eigen::Matrix<double, 8, 1> lo = Eigen::Matrix<double, 8, 1>::Constant(-0.3);
  const Eigen::Matrix<double, 8, 1> hi = Eigen::Matrix<double, 8, 1>::Constant(0.7);
  REQUIRE(placeGrid(net, lo, hi, std::vector<Index>(8, 2)) == 256);
  for (Index i = 0; i < 256; ++i)
    for (Index k = 0; k < 8; ++k) CHECK(net.centre(i)(k) == ((i >> k) & 1 ? 0.7 : -0.3));
}

TEST_CASE("placeGrid rejects bad bounds, counts and oversize grids", "[growth][grid][bad-input]") {
  GaussianSoftmaxNetwork<2, 1> net(ShapeMatrix<2>::uniform(2, 1.0), 1, {.maxUnits = 10});
  const Eigen::Vector2d lo(0, 0), hi(1, 1);
  REQUIRE_THROWS_MATCHES(placeGrid(net, Eigen::VectorXd::Zero(3), hi, {2, 2}),
                         std::invalid_argument,
                         Message("placeGrid: expected 2 bounds and counts, got 3, 2 and 2"));
  REQUIRE_THROWS_MATCHES(placeGrid(net, lo, hi, {2}), std::invalid_argument,
                         Message("placeGrid: expected 2 bounds and counts, got 2, 2 and 1"));
  REQUIRE_THROWS_MATCHES(placeGrid(net, lo, hi, {2, 0}), std::invalid_argument,
                         Message("placeGrid: counts[1] must be >= 1, got 0"));
  REQUIRE_THROWS_MATCHES(placeGrid(net, Eigen::Vector2d(0, 2), hi, {2, 2}), std::invalid_argument,
                         Message("placeGrid: lower[1] = 2 exceeds upper[1] = 1"));
  REQUIRE_THROWS_MATCHES(
      placeGrid(net, Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0), hi, {2, 2}),
      std::invalid_argument,
      Message("placeGrid: bounds must be finite, got lower[0] = nan and upper[0] = 1"));
  REQUIRE_THROWS_MATCHES(
      placeGrid(net, lo, Eigen::Vector2d(1, std::numeric_limits<double>::infinity()), {2, 2}),
      std::invalid_argument,
      Message("placeGrid: bounds must be finite, got lower[1] = 0 and upper[1] = inf"));
  REQUIRE_THROWS_MATCHES(placeGrid(net, lo, hi, {4, 3}), std::invalid_argument,
                         Message("placeGrid: a grid of 12 units exceeds maxUnits = 10"));
  REQUIRE(placeGrid(net, lo, hi, {3, 3}) == 9);
  REQUIRE_THROWS_MATCHES(placeGrid(net, lo, hi, {2, 1}), std::invalid_argument,
                         Message("placeGrid: a grid of 2 units exceeds maxUnits = 10"));
  CHECK(net.units() == 9);  // a rejected grid adds nothing
  CHECK(net.refusedAllocations() == 0);
}

TEMPLATE_LIST_TEST_CASE("NoGrowth never changes the network", "[growth][no-growth]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  static_assert(GrowthPolicyFor<NoGrowth, Net>);
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0501));
  Net net = randomNetwork<Net>(rng, n, 5, false);
  NoGrowth growth;
  auto ws = net.makeWorkspace();
  const auto generation = net.generation();
  growth.beginTrial(net);
  for (int k = 0; k < 20; ++k) {
    const VectorX<Scalar> s = randomVector<Scalar>(rng, n, -50, 50);  // far: A-GSBFN would add
    net.evaluate(s, ws);
    const GrowthEvent event = growth.afterStep(net, s, ws, Scalar(100));
    CHECK_FALSE((event.allocated || event.eliminated || event.refused));
  }
  CHECK(net.generation() == generation);
  CHECK(growth.counters() == GrowthCounters{});
}
