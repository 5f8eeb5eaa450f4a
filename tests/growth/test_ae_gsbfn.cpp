// AeGsbfnGrowth (paper eqs. 11-13), pinned step by step: the tau block after
// an elimination, the xi sequence of eq. 13 and the exact step it crosses
// xi_max, the psi threshold, one elimination per step (largest xi), trial
// resets, counters and the unit cap.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "../network/network_test_support.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;

namespace {

/// The control period of every policy below, s.
constexpr double kDt = 0.01;

/// A small harness: one network, one policy, a step = evaluate + afterStep.
template <class Net>
struct Harness {
  Net net;
  AeGsbfnGrowth growth;
  typename Net::Workspace ws;
  GrowthCounters seen;  // counted from the events, to compare with the policy

  Harness(Index n, AeGsbfnGrowth::Params params, typename Net::Params netParams = {})
      : net(ShapeMatrix<Net::StateDimAtCompileTime, typename Net::ScalarType>::uniform(
                n, typename Net::ScalarType(1)),
            1, netParams),
        growth(params, kDt),
        ws(net.makeWorkspace()) {}

  GrowthEvent step(const typename Net::StateVector& s, double h) {
    net.evaluate(s, ws);
    const GrowthEvent event = growth.afterStep(net, s, ws, typename Net::ScalarType(h));
    seen.allocations += event.allocated;
    seen.eliminations += event.eliminated;
    seen.refusals += event.refused;
    CHECK(growth.counters() == seen);
    return event;
  }
};

/// Parameters with short times so that scripts stay short: T_add = 5 steps,
/// T_erase = 3 steps, eta = 0.9, xi_max = 5 (at dt = kDt).
AeGsbfnGrowth::Params shortTimes() {
  AeGsbfnGrowth::Params p;
  p.tAdd = 0.05;
  p.tErase = 0.03;
  return p;
}

using Net2 = GaussianSoftmaxNetwork<2, 1>;
const Eigen::Vector2d kOrigin(0, 0);
const Eigen::Vector2d kFar(100, 0);  // a ~ 0 for every unit used below

}  // namespace

TEST_CASE("AE-GSBFN defaults are the stand-up values and tau starts at T_add + dt",
          "[growth][ae-gsbfn]") {
  const AeGsbfnGrowth growth({}, 0.01);
  CHECK(growth.params().allocation.deltaMax == 0.5);
  CHECK(growth.params().allocation.aMin == 0.4);
  CHECK(growth.params().tAdd == 1.0);
  CHECK(growth.params().eta == 0.9);
  CHECK(growth.params().xiMax == 5.0);
  CHECK(growth.params().tErase == 3.0);
  CHECK(growth.dt() == 0.01);
  CHECK(growth.allocationBlockSteps() == 100);  // floor(1.0 / 0.01) despite rounding
  CHECK(growth.eraseAgeSteps() == 300);
  CHECK(growth.state().stepsSinceElimination == 101);
  CHECK(growth.timeSinceElimination() == Approx(1.01).epsilon(1e-12));
}

TEMPLATE_TEST_CASE("eq. 13 at a state on a centre: xi_k = sum eta^j, eliminated at step 7",
                   "[growth][ae-gsbfn]", float, double) {
  using Net = GaussianSoftmaxNetwork<3, 1, TestType>;
  AeGsbfnGrowth::Params p = shortTimes();
  Harness<Net> h(3, p);
  const typename Net::StateVector centre(0.5, -0.25, 1.0);
  h.net.addUnit(centre);
  h.net.unitAgeSteps()(0) = 1000;  // old enough: only xi decides
  const std::uint64_t id = h.net.unitId(0);
  // xi_k = (1 - 0.9^k) / (1 - 0.9): 1, 1.9, 2.71, 3.439, 4.0951, 4.68559, 5.217031
  double expected = 0.0;
  for (int k = 1; k <= 7; ++k) {
    INFO("step " << k);
    expected = 0.9 * expected + 1.0;
    const GrowthEvent event = h.step(centre, 0.0);
    REQUIRE(h.ws.activations()(0) == TestType(1));
    if (k < 7) {
      REQUIRE_FALSE(event.eliminated);
      REQUIRE(h.net.units() == 1);
      CHECK(double(h.net.activationTrace()(0)) ==
            Approx(expected).epsilon(Tolerance<TestType>::relative));
      CHECK(h.net.activationTrace()(0) <= TestType(5.0));
    } else {
      CHECK(expected > 5.0);
      REQUIRE(event.eliminated);
      CHECK(event.eliminatedUnitId == id);
      CHECK(h.net.empty());
    }
  }
  CHECK(h.growth.counters().eliminations == 1);
}

TEST_CASE("elimination needs xi > xi_max (strict), whatever the age beyond T_erase",
          "[growth][ae-gsbfn]") {
  for (const double post : {4.999, 5.0, 5.001}) {
    INFO("xi after the update = " << post);
    Harness<Net2> h(2, shortTimes());
    h.net.addUnit(kOrigin);
    h.net.unitAgeSteps()(0) = 1000;
    // At kFar a ~ 0, so eq. 13 gives xi = 0.9 * xi_before.
    h.net.activationTrace()(0) = post / 0.9;
    const GrowthEvent event = h.step(kFar, 0.0);
    CHECK(event.eliminated == (0.9 * (post / 0.9) > 5.0));
  }
}

TEST_CASE("elimination needs psi > T_erase: exactly floor(T_erase/dt) + 1 steps of age",
          "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, shortTimes());  // T_erase = 3 steps
  // The first step on an empty network allocates at s(t); the unit's age is
  // one step when the step ends.
  REQUIRE(h.step(kOrigin, 0.0).allocated);
  CHECK(h.net.unitAgeSteps()(0) == 1);
  for (int m = 1; m <= 4; ++m) {
    INFO("age at the start of the step: " << m << " steps");
    h.net.activationTrace()(0) = 100.0;  // xi stays far above xi_max
    REQUIRE(h.net.unitAgeSteps()(0) == m);
    const GrowthEvent event = h.step(kFar, 0.0);
    // psi = m dt > T_erase = 3 dt only from m = 4.
    CHECK(event.eliminated == (m == 4));
    if (m < 4) CHECK(h.net.unitAgeSteps()(0) == m + 1);
  }
  CHECK(h.net.empty());
}

TEST_CASE("after an elimination exactly floor(T_add/dt) steps are blocked", "[growth][ae-gsbfn]") {
  for (const double tAdd : {0.05, 0.0, 1.0}) {
    INFO("T_add = " << tAdd);
    AeGsbfnGrowth::Params p = shortTimes();
    p.tAdd = tAdd;
    Harness<Net2> h(2, p);
    const std::int64_t blocked = h.growth.allocationBlockSteps();
    CHECK(blocked == std::int64_t(std::floor(tAdd / 0.01 + 1e-9)));
    h.net.addUnit(kOrigin);
    h.net.unitAgeSteps()(0) = 1000;
    h.net.activationTrace()(0) = 100.0;
    // The eliminating step itself wants a unit (far from every centre, big
    // h) and is blocked too: tau was just reset to 0.
    const GrowthEvent elimination = h.step(kFar, 10.0);
    REQUIRE(elimination.eliminated);
    CHECK_FALSE(elimination.allocated);
    CHECK(h.net.empty());
    CHECK(h.growth.state().stepsSinceElimination == 1);
    for (std::int64_t k = 1; k <= blocked; ++k) {
      INFO("step " << k << " after the elimination");
      // An empty network wants a unit every step; tau forbids it.
      REQUIRE_FALSE(h.step(kFar, 10.0).allocated);
    }
    CHECK(h.growth.timeSinceElimination() == Approx(double(blocked + 1) * 0.01));
    const GrowthEvent next = h.step(kFar, 10.0);
    CHECK(next.allocated);
    CHECK(h.growth.counters().allocations == 1);
  }
}

TEST_CASE("the first allocations are not blocked by tau", "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, {});  // defaults: T_add = 1 s
  CHECK(h.step(kOrigin, 0.0).allocated);
  CHECK(h.step(kFar, 1.0).allocated);
  CHECK(h.step(-kFar, -1.0).allocated);
  CHECK(h.net.units() == 3);
  // AE adds the same criterion as A-GSBFN: a small |h| or a large a does not allocate.
  CHECK_FALSE(h.step(Eigen::Vector2d(0, 50), 0.5).allocated);
  CHECK_FALSE(h.step(Eigen::Vector2d(0.1, 0), 1.0).allocated);
  CHECK_FALSE(h.step(Eigen::Vector2d(0, 50), std::numeric_limits<double>::quiet_NaN()).allocated);
}

TEST_CASE("at most one elimination per step, the unit with the largest xi", "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, shortTimes());
  for (int i = 0; i < 4; ++i) h.net.addUnit(Eigen::Vector2d(i, 0));
  h.net.unitAgeSteps().setConstant(1000);
  // Unit 3 is below xi_max and must survive; the others leave largest first.
  h.net.activationTrace() << 10.0, 30.0, 20.0, 1.0;
  const std::uint64_t expectedOrder[] = {h.net.unitId(1), h.net.unitId(2), h.net.unitId(0)};
  for (const std::uint64_t id : expectedOrder) {
    const Index before = h.net.units();
    const GrowthEvent event = h.step(kFar, 0.0);
    REQUIRE(event.eliminated);
    CHECK(event.eliminatedUnitId == id);
    CHECK(h.net.units() == before - 1);
  }
  CHECK_FALSE(h.step(kFar, 0.0).eliminated);
  REQUIRE(h.net.units() == 1);
  CHECK(h.net.centre(0)(0) == 3.0);
  CHECK(h.growth.counters().eliminations == 3);

  SECTION("ties go to the lowest index") {
    Harness<Net2> t(2, shortTimes());
    for (int i = 0; i < 3; ++i) t.net.addUnit(Eigen::Vector2d(i, 0));
    t.net.unitAgeSteps().setConstant(1000);
    t.net.activationTrace() << 7.0, 9.0, 9.0;
    const std::uint64_t id = t.net.unitId(1);
    CHECK(t.step(kFar, 0.0).eliminatedUnitId == id);
  }
  SECTION("a unit too young is passed over for an older one with smaller xi") {
    Harness<Net2> t(2, shortTimes());
    for (int i = 0; i < 2; ++i) t.net.addUnit(Eigen::Vector2d(i, 0));
    t.net.unitAgeSteps() << 1000, 2;
    t.net.activationTrace() << 7.0, 90.0;
    const std::uint64_t id = t.net.unitId(0);
    CHECK(t.step(kFar, 0.0).eliminatedUnitId == id);
  }
}

TEST_CASE("beginTrial resets xi but not psi or tau", "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, shortTimes());
  h.net.addUnit(kOrigin);
  h.net.addUnit(Eigen::Vector2d(1, 0));
  for (int k = 0; k < 3; ++k) h.step(Eigen::Vector2d(0.5, 0), 0.0);
  REQUIRE((h.net.activationTrace().array() > 0).all());
  const Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1> ages = h.net.unitAgeSteps();
  const AeGsbfnGrowth::State state = h.growth.state();
  h.growth.beginTrial(h.net);
  CHECK(h.net.activationTrace().isZero(0));
  CHECK(h.net.unitAgeSteps() == ages);
  CHECK(h.growth.state() == state);
  CHECK(ages(0) == 3);
}

TEST_CASE("every psi and tau advance one step per afterStep, a new unit starts at age 0",
          "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, {});
  h.net.addUnit(kOrigin);
  const std::int64_t tau0 = h.growth.state().stepsSinceElimination;
  h.step(Eigen::Vector2d(0.1, 0), 0.0);
  CHECK(h.net.unitAgeSteps()(0) == 1);
  REQUIRE(h.step(kFar, 1.0).allocated);
  CHECK(h.net.unitAgeSteps()(0) == 2);
  CHECK(h.net.unitAgeSteps()(1) == 1);  // allocated this step: age 0, then advanced
  CHECK(h.net.activationTrace()(1) == 0.0);
  CHECK(h.growth.state().stepsSinceElimination == tau0 + 2);
}

TEST_CASE("AE-GSBFN respects the unit cap and counts refusals", "[growth][ae-gsbfn]") {
  Harness<Net2> h(2, shortTimes(), {.maxUnits = 1});
  CHECK(h.step(kOrigin, 0.0).allocated);
  for (int k = 0; k < 3; ++k) {
    const GrowthEvent event = h.step(Eigen::Vector2d(50.0 * (k + 1), 0), 1.0);
    CHECK(event.refused);
    CHECK_FALSE(event.allocated);
  }
  CHECK(h.growth.counters().refusals == 3);
  CHECK(h.net.refusedAllocations() == 3);
  CHECK(h.net.units() == 1);
}

TEST_CASE("a scripted random run: the counters equal the events", "[growth][ae-gsbfn]") {
  RandomStream rng(testSeed(0x5eed0401));
  Harness<Net2> h(2, shortTimes(), {.maxUnits = 12});
  std::int64_t units = 0;
  Eigen::Vector2d s(0, 0);
  for (int k = 0; k < 3000; ++k) {
    // A walk that lingers: mostly small moves, sometimes a jump.
    if (rng.below(20) == 0) s = Eigen::Vector2d(rng.uniform(-8, 8), rng.uniform(-8, 8));
    s += Eigen::Vector2d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    const GrowthEvent event = h.step(s, rng.uniform(-1.5, 1.5));
    units += std::int64_t(event.allocated) - std::int64_t(event.eliminated);
    REQUIRE(h.net.units() == units);
    CHECK_FALSE((event.allocated && event.eliminated));  // tau forbids both in one step
  }
  CHECK(h.seen.allocations > 0);
  CHECK(h.seen.eliminations > 0);
}

TEST_CASE("AE-GSBFN parameters: each bad field, several reported at once", "[growth][bad-input]") {
  using Catch::Matchers::Message;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto change) {
    AeGsbfnGrowth::Params p;
    change(p);
    return p;
  };
  const std::pair<AeGsbfnGrowth::Params, const char*> cases[] = {
      {with([](auto& p) { p.tAdd = -1; }), "tAdd must be finite and >= 0, got -1"},
      {with([&](auto& p) { p.tAdd = nan; }), "tAdd must be finite and >= 0, got nan"},
      {with([](auto& p) { p.eta = 1.0; }), "eta must be in [0, 1), got 1"},
      {with([](auto& p) { p.eta = -0.1; }), "eta must be in [0, 1), got -0.10000000000000001"},
      {with([](auto& p) { p.xiMax = 0; }), "xiMax must be finite and > 0, got 0"},
      {with([](auto& p) { p.xiMax = std::numeric_limits<double>::infinity(); }),
       "xiMax must be finite and > 0, got inf"},
      {with([](auto& p) { p.tErase = -3; }), "tErase must be finite and >= 0, got -3"},
      {with([](auto& p) { p.allocation.deltaMax = -0.5; }),
       "deltaMax must be finite and >= 0, got -0.5"},
      {with([](auto& p) { p.allocation.aMin = 2; }), "aMin must be in (0, 1), got 2"},
  };
  for (const auto& [params, message] : cases)
    REQUIRE_THROWS_MATCHES(AeGsbfnGrowth(params, kDt), std::invalid_argument,
                           Message(std::string("AeGsbfnGrowth::Params: ") + message));
  for (const auto& [dt, message] : {std::pair{0.0, "dt must be finite and > 0, got 0"},
                                    std::pair{nan, "dt must be finite and > 0, got nan"}})
    REQUIRE_THROWS_MATCHES(AeGsbfnGrowth({}, dt), std::invalid_argument,
                           Message(std::string("AeGsbfnGrowth::Params: ") + message));
  AeGsbfnGrowth::Params many;
  many.allocation.aMin = 0;
  many.eta = 2;
  REQUIRE_THROWS_MATCHES(AeGsbfnGrowth(many, -0.01), std::invalid_argument,
                         Message("AeGsbfnGrowth::Params: aMin must be in (0, 1), got 0; "
                                 "eta must be in [0, 1), got 2; "
                                 "dt must be finite and > 0, got -0.01"));
  AeGsbfnGrowth growth({}, kDt);
  REQUIRE_THROWS_MATCHES(
      growth.restore({.stepsSinceElimination = -1, .counters = {}}), std::invalid_argument,
      Message("AeGsbfnGrowth::restore: stepsSinceElimination must be >= 0, got -1"));
  const AeGsbfnGrowth::State s{.stepsSinceElimination = 7, .counters = {1, 2, 3}};
  growth.restore(s);
  CHECK(growth.state() == s);
}
