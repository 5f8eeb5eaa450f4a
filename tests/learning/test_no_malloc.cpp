// act + learn on fixed dimensions allocates no heap memory unless a unit is
// added beyond the reserved capacity (docs/learning.md).
//
// Both detectors of heap_probe.hpp (Eigen's EIGEN_RUNTIME_NO_MALLOC check
// and a counting operator new) are armed while a step runs.
#include <vector>

#include "heap_probe.hpp"  // first: it redefines eigen_assert before Eigen

#include <catch2/catch.hpp>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/no_noise.hpp"
#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::heapCallsDuring;

namespace {

template <class Agent>
void placeUnits(Agent& agent, Index units, RandomStream& rng) {
  for (Index i = 0; i < units; ++i) {
    Vector<typename Agent::ScalarType, 8> c;
    for (Index k = 0; k < 8; ++k) c(k) = typename Agent::ScalarType(rng.uniform(-1, 1));
    agent.actorNetwork().addUnit(c);
    agent.criticNetwork().addUnit(c);
  }
}

const Eigen::VectorXd paperShape =
    (Eigen::VectorXd(8) << 1.0, 0.57, 1.0, 0.57, 1.0, 0.57, 1.0, 0.57).finished();

}  // namespace

TEST_CASE("the detectors work", "[learning][no_malloc]") {
  REQUIRE_THROWS_WITH(heapCallsDuring([] { Eigen::VectorXd v(10); }),
                      Catch::Contains("is_malloc_allowed"));
#if AEGSBFN_TEST_COUNT_NEW
  REQUIRE(heapCallsDuring([] { std::vector<int> v(3); }) == 1);
#else
  WARN("operator new is not counted under AddressSanitizer (see above)");
#endif
  REQUIRE(heapCallsDuring([] {
            Eigen::Matrix<double, 8, 1> v = Eigen::Matrix<double, 8, 1>::Ones();
            (void)v;
          }) == 0);
}

TEMPLATE_TEST_CASE("act + learn with 72 fixed units allocate nothing", "[learning][no_malloc]",
                   WhiteGaussianNoise, ValueScaledNoise, LowPassNoise, NoNoise) {
  using Agent = ActorCritic<8, 3, NoGrowth, NoGrowth, TestType>;
  const auto shape = ShapeMatrix<8>::diagonal(paperShape);
  ActorCriticParams params;
  SECTION("eq. 4") {}
  SECTION("eq. 4 and the clip of the opt-in actor weight bound") {
    params.actor.weightBound = 0.05;
  }
  Agent agent(params, typename Agent::ActorNetwork(shape, 3), typename Agent::CriticNetwork(shape),
              {}, {}, {}, RandomStream(1));
  RandomStream rng(aegsbfn::test::testSeed(31));
  placeUnits(agent, 72, rng);
  Vector<double, 8> s = Vector<double, 8>::Zero(), next;
  for (int trial = 0; trial < 3; ++trial) {
    agent.beginTrial(s);
    for (int k = 0; k < 300; ++k) {
      for (Index i = 0; i < 8; ++i) next(i) = 0.9 * s(i) + 0.3 * rng.normal();
      const double reward = -next.squaredNorm();
      const bool truncated = k == 299;
      REQUIRE(heapCallsDuring([&] {
                const auto& u = agent.act(s);
                next(0) += 0.01 * u(0);
                agent.learn(reward, next, false, truncated);
              }) == 0);
      s = next;
    }
  }
  REQUIRE(agent.counters().steps == 900);
  if (params.actor.weightBound > 0.0)
    CHECK(agent.actorNetwork().weightMatrix().cwiseAbs().maxCoeff() <= params.actor.weightBound);
}

TEST_CASE("act + learn with AE-GSBFN growth allocate nothing within the reserved capacity",
          "[learning][no_malloc]") {
  using Agent = ActorCritic<8, 3, AeGsbfnGrowth, AeGsbfnGrowth, LowPassNoise, float>;
  const auto shape = ShapeMatrix<8, float>::diagonal(paperShape.cast<float>());
  AeGsbfnGrowth::Params gp;
  gp.allocation.deltaMax = 0.0;  // allocate wherever the state is new
  gp.tErase = 0.5;
  gp.xiMax = 2.0;  // and eliminate often
  Agent agent(ActorCriticParams{}, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), gp,
              gp, {}, RandomStream(2));
  const Index capacity = agent.criticNetwork().capacity();
  RandomStream rng(aegsbfn::test::testSeed(32));
  Vector<double, 8> s = Vector<double, 8>::Zero(), next;
  for (int trial = 0; trial < 4; ++trial) {
    agent.beginTrial(s);
    for (int k = 0; k < 400; ++k) {
      // mostly a slow drift (units accumulate xi and get eliminated), sometimes a jump
      for (Index i = 0; i < 8; ++i) next(i) = s(i) + (k % 50 == 0 ? 2.0 : 0.02) * rng.normal();
      const bool terminal = k == 399 && trial % 2 == 0;
      const bool truncated = k == 399 && !terminal;
      REQUIRE(heapCallsDuring([&] {
                agent.act(s);
                agent.learn(-1.0, next, terminal, truncated);
              }) == 0);
      s = next;
    }
  }
  const auto a = agent.actorGrowth().counters(), c = agent.criticGrowth().counters();
  INFO("actor " << a.allocations << "/" << a.eliminations << ", critic " << c.allocations << "/"
                << c.eliminations);
  REQUIRE(a.allocations > 10);
  REQUIRE(c.allocations > 10);
  REQUIRE(a.eliminations + c.eliminations > 0);
  REQUIRE(agent.criticNetwork().units() < capacity);
  REQUIRE(agent.actorNetwork().capacity() == capacity);
}
