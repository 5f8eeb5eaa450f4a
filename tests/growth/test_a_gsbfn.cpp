// AGsbfnGrowth and the allocation criterion (paper eq. 10), pinned step by
// step: both sides of each threshold, a NaN TD signal, the first unit, the
// unit cap, and the log-domain decision (docs/growth.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "../network/network_test_support.hpp"
#include "aegsbfn/growth/a_gsbfn.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;

namespace {

/// A state at M-scaled distance r from the origin along the first axis
/// (M = I), so that log a = -r^2 / 2 for a unit at the origin.
template <class Net>
typename Net::StateVector stateWithLogActivation(Index n, double logA) {
  typename Net::StateVector s = Net::StateVector::Zero(n);
  s(0) = typename Net::ScalarType(std::sqrt(-2.0 * logA));
  return s;
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("A-GSBFN allocates exactly when |h| > delta_max and max a < a_min",
                        "[growth][a-gsbfn]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  Net net(ShapeMatrix<TestType::StateDim, Scalar>::uniform(n, Scalar(1)), kOutDim);
  AGsbfnGrowth growth;  // delta_max = 0.5, a_min = 0.4
  const double deltaMax = growth.params().allocation.deltaMax;
  const double logAMin = std::log(growth.params().allocation.aMin);
  auto ws = net.makeWorkspace();
  std::uint64_t allocations = 0;

  auto step = [&](const typename Net::StateVector& s, double h) {
    net.evaluate(s, ws);
    const GrowthEvent event = growth.afterStep(net, s, ws, Scalar(h));
    allocations += event.allocated ? 1 : 0;
    CHECK_FALSE(event.eliminated);
    CHECK_FALSE(event.refused);
    CHECK(growth.counters().allocations == allocations);
    return event;
  };

  // A NaN or infinite TD signal never allocates, not even the first unit.
  const typename Net::StateVector origin = Net::StateVector::Zero(n);
  CHECK_FALSE(step(origin, std::numeric_limits<double>::quiet_NaN()).allocated);
  CHECK_FALSE(step(origin, std::numeric_limits<double>::infinity()).allocated);
  CHECK(net.empty());
  // An empty network takes its first unit whatever h is, at s(t).
  const GrowthEvent first = step(origin, 0.0);
  REQUIRE(first.allocated);
  CHECK(first.allocatedUnit == 0);
  CHECK(net.units() == 1);
  CHECK(net.centre(0).isZero(0));
  CHECK(net.weights(0).isZero(0));

  const double below = logAMin * 1.01;  // a just under a_min
  const double above = logAMin * 0.99;  // a just over a_min
  struct Case {
    double logA, h;
    bool allocates;
  };
  const Case cases[] = {
      {below, deltaMax * 1.01, true},
      {below, -deltaMax * 1.01, true},  // |h| counts, not h
      {below, deltaMax, false},         // strict: |h| == delta_max is not enough
      {below, deltaMax * 0.99, false},
      {below, std::numeric_limits<double>::quiet_NaN(), false},
      {above, deltaMax * 1.01, false},
      {above, 100.0, false},
      {-20.0, 100.0, true},
  };
  for (const Case& c : cases) {
    INFO("log a = " << c.logA << ", h = " << c.h);
    // Remove any unit added by a previous case, so that the only unit is the
    // one at the origin.
    while (net.units() > 1) net.removeUnit(net.units() - 1);
    const typename Net::StateVector s = stateWithLogActivation<Net>(n, c.logA);
    const Index before = net.units();
    const GrowthEvent event = step(s, c.h);
    REQUIRE((double(ws.maxLogActivation()) < logAMin) == (c.logA == below || c.logA == -20.0));
    CHECK(event.allocated == c.allocates);
    CHECK(net.units() == before + (c.allocates ? 1 : 0));
    if (c.allocates) {
      CHECK(event.allocatedUnit == before);
      CHECK(VectorX<Scalar>(net.centre(before)) == VectorX<Scalar>(s));
      CHECK(net.weights(before).isZero(0));
    }
  }
}

TEST_CASE("A-GSBFN uses the largest activation over all units", "[growth][a-gsbfn]") {
  using Net = GaussianSoftmaxNetwork<2, 1>;
  Net net(ShapeMatrix<2>::uniform(2, 1.0), 1);
  net.addUnit(Eigen::Vector2d(0, 0));
  net.addUnit(Eigen::Vector2d(10, 0));
  AGsbfnGrowth growth;
  auto ws = net.makeWorkspace();
  const Eigen::Vector2d nearSecond(10.5, 0);  // a_0 ~ 0, a_1 = exp(-0.125) > a_min
  net.evaluate(nearSecond, ws);
  CHECK_FALSE(growth.afterStep(net, nearSecond, ws, 10.0).allocated);
  const Eigen::Vector2d between(5, 0);  // both tiny
  net.evaluate(between, ws);
  CHECK(growth.afterStep(net, between, ws, 10.0).allocated);
  CHECK(net.units() == 3);
}

TEST_CASE("A-GSBFN respects the unit cap and counts refusals in network and policy",
          "[growth][a-gsbfn]") {
  using Net = GaussianSoftmaxNetwork<1, 1>;
  Net net(ShapeMatrix<1>::uniform(1, 1.0), 1, {.maxUnits = 2});
  AGsbfnGrowth growth;
  auto ws = net.makeWorkspace();
  int refusedEvents = 0;
  for (int k = 0; k < 6; ++k) {
    const Eigen::Matrix<double, 1, 1> s(10.0 * k);  // always far from every unit
    net.evaluate(s, ws);
    const GrowthEvent event = growth.afterStep(net, s, ws, 1.0);
    CHECK(event.allocated == (k < 2));
    CHECK(event.refused == (k >= 2));
    refusedEvents += event.refused ? 1 : 0;
  }
  CHECK(net.units() == 2);
  CHECK(growth.counters().allocations == 2);
  CHECK(growth.counters().refusals == 4);
  CHECK(net.refusedAllocations() == 4);
  CHECK(refusedEvents == 4);
  CHECK(growth.counters().eliminations == 0);
}

TEST_CASE("L2: allocation is decided in the log domain", "[growth][L2]") {
  SECTION("double: log a ~ -800, every a_i underflows to 0") {
    using Net = GaussianSoftmaxNetwork<2, 1>;
    Net net(ShapeMatrix<2>::uniform(2, 1.0), 1);
    net.addUnit(Eigen::Vector2d(0, 0));
    auto ws = net.makeWorkspace();
    const Eigen::Vector2d s(40.0, 0.0);  // log a = -800 exactly
    net.evaluate(s, ws);
    CHECK(ws.maxLogActivation() == -800.0);
    CHECK(ws.maxActivation() == 0.0);
    CHECK(ws.activations()(0) == 0.0);
    // The smallest positive a_min a double can hold still lies above
    // exp(-800): max log a < log a_min holds and the unit is allocated.
    for (const double aMin : {0.4, 1e-300, std::numeric_limits<double>::denorm_min()}) {
      AGsbfnGrowth growth({.allocation = {.deltaMax = 0.5, .aMin = aMin}});
      INFO("a_min = " << aMin);
      REQUIRE(ws.maxLogActivation() < std::log(aMin));
      CHECK(growth.params().allocation.wantsUnit(ws.units(), ws.maxLogActivation(), 1.0));
    }
    AGsbfnGrowth growth({.allocation = {.deltaMax = 0.5, .aMin = 1e-300}});
    CHECK(growth.afterStep(net, s, ws, 1.0).allocated);
  }
  SECTION("float: underflow of a would cause a spurious allocation, log a does not") {
    using Net = GaussianSoftmaxNetwork<1, 1, float>;
    Net net(ShapeMatrix<1, float>::uniform(1, 1.0f), 1);
    net.addUnit(Eigen::Matrix<float, 1, 1>(0.0f));
    auto ws = net.makeWorkspace();
    // a_min = 1e-50 (log = -115.13) is far below the smallest float.
    AGsbfnGrowth growth({.allocation = {.deltaMax = 0.5, .aMin = 1e-50}});
    // log a = -110: a = 1.7e-48 > a_min, but as a float it underflows to 0.
    const Eigen::Matrix<float, 1, 1> near(std::sqrt(220.0f));
    net.evaluate(near, ws);
    REQUIRE(ws.activations()(0) == 0.0f);
    REQUIRE(std::abs(ws.maxLogActivation() + 110.0f) < 1e-3f);
    CHECK_FALSE(growth.afterStep(net, near, ws, 1.0f).allocated);
    // log a = -120 < log a_min: allocated.
    const Eigen::Matrix<float, 1, 1> far(std::sqrt(240.0f));
    net.evaluate(far, ws);
    CHECK(growth.afterStep(net, far, ws, 1.0f).allocated);
    CHECK(growth.counters().allocations == 1);
  }
}

TEST_CASE("AllocationCriterion parameters are validated", "[growth][bad-input]") {
  using Catch::Matchers::Message;
  REQUIRE_THROWS_MATCHES(AGsbfnGrowth({.allocation = {.deltaMax = -1.0, .aMin = 0.4}}),
                         std::invalid_argument,
                         Message("AGsbfnGrowth::Params: deltaMax must be finite and >= 0, got -1"));
  REQUIRE_THROWS_MATCHES(
      AGsbfnGrowth(
          {.allocation = {.deltaMax = std::numeric_limits<double>::infinity(), .aMin = 1.0}}),
      std::invalid_argument,
      Message("AGsbfnGrowth::Params: deltaMax must be finite and >= 0, got inf; "
              "aMin must be in (0, 1), got 1"));
  REQUIRE_THROWS_MATCHES(AGsbfnGrowth({.allocation = {.deltaMax = 0.5, .aMin = 0.0}}),
                         std::invalid_argument,
                         Message("AGsbfnGrowth::Params: aMin must be in (0, 1), got 0"));
  REQUIRE_THROWS_MATCHES(
      AGsbfnGrowth(
          {.allocation = {.deltaMax = 0.5, .aMin = std::numeric_limits<double>::quiet_NaN()}}),
      std::invalid_argument, Message("AGsbfnGrowth::Params: aMin must be in (0, 1), got nan"));
  const AGsbfnGrowth defaults;
  CHECK(defaults.params().allocation.deltaMax == 0.5);
  CHECK(defaults.params().allocation.aMin == 0.4);
}
