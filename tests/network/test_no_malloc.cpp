// With EIGEN_RUNTIME_NO_MALLOC, Eigen checks every heap allocation it makes
// against a runtime switch. This test turns the switch off around the step
// calls and shows that, on fixed dimensions, evaluate, recomputeOutput and
// AeGsbfnGrowth::afterStep (when no unit is added) allocate nothing once the
// workspace exists. Eigen reports a forbidden allocation through
// eigen_assert, which is redefined here to throw, so the test can also show
// that the check does fire (instead of aborting) and works in Release builds.
#include <stdexcept>

namespace aegsbfn::test {
struct EigenAssertionFailure : std::logic_error {
  using std::logic_error::logic_error;
};
}  // namespace aegsbfn::test

#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : throw ::aegsbfn::test::EigenAssertionFailure(#x))
#define EIGEN_RUNTIME_NO_MALLOC

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"
#include "network_test_support.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;

namespace {

/// Forbids Eigen heap allocations for its lifetime.
struct NoMallocScope {
  NoMallocScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMallocScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMallocScope(const NoMallocScope&) = delete;
  NoMallocScope& operator=(const NoMallocScope&) = delete;
};

template <int StateDim, class Scalar>
void checkStepAllocatesNothing(bool fullShape) {
  using Net = GaussianSoftmaxNetwork<StateDim, 3, Scalar>;
  RandomStream rng(testSeed(0x5eed0301));
  Net net = randomNetwork<Net>(rng, StateDim, 40, fullShape);
  // Age the units so that elimination is possible (removal allocates nothing).
  net.unitAgeSteps().setConstant(1000);
  AeGsbfnGrowth growth({}, 0.01);
  auto ws = net.makeWorkspace();
  typename Net::StateVector s = net.centre(7);
  std::size_t eliminations = 0;
  {
    NoMallocScope scope;
    for (int step = 0; step < 200; ++step) {
      net.evaluate(s, ws);
      net.weights(0)(0) += Scalar(0.01);
      net.recomputeOutput(ws);
      // h = 0 never asks for a unit on a non-empty network.
      const GrowthEvent event = growth.afterStep(net, s, ws, Scalar(0));
      eliminations += event.eliminated ? 1 : 0;
      s(0) += Scalar(0.001);
    }
  }
  CHECK_FALSE(growth.counters().allocations);
  // Staying near one centre must have eliminated units along the way, so the
  // removal path ran under the check too.
  CHECK(eliminations > 0);
  CHECK(growth.counters().eliminations == eliminations);
}

}  // namespace

TEST_CASE("the no-malloc check fires on a heap allocation", "[network][no-malloc]") {
  Eigen::VectorXd x = Eigen::VectorXd::Ones(16);
  NoMallocScope scope;
  CHECK_THROWS_AS(Eigen::VectorXd(32), EigenAssertionFailure);
  CHECK_THROWS_AS(Eigen::VectorXd(x + x), EigenAssertionFailure);  // a dynamic temporary
  CHECK_NOTHROW(Eigen::Matrix<double, 8, 1>::Ones().eval());       // fixed size: on the stack
}

TEST_CASE("a step on fixed dimensions allocates no heap memory", "[network][no-malloc]") {
  SECTION("StateDim 8, double, diagonal M") {
    checkStepAllocatesNothing<8, double>(false);
  }
  SECTION("StateDim 8, double, full M") {
    checkStepAllocatesNothing<8, double>(true);
  }
  SECTION("StateDim 20, float, diagonal M") {
    checkStepAllocatesNothing<20, float>(false);
  }
  SECTION("StateDim 2, double, full M") {
    checkStepAllocatesNothing<2, double>(true);
  }
}

TEST_CASE("addUnit may allocate: it is the one step part outside the guarantee",
          "[network][no-malloc]") {
  using Net = GaussianSoftmaxNetwork<2, 1>;
  Net net(ShapeMatrix<2>::uniform(2, 1.0), 1, {.initialCapacity = 1});
  net.addUnit(Eigen::Vector2d(0, 0));
  NoMallocScope scope;
  CHECK_THROWS_AS(net.addUnit(Eigen::Vector2d(1, 0)), EigenAssertionFailure);  // grows capacity
}
