// act + learn on fixed dimensions allocates no heap memory unless a unit is
// added beyond the reserved capacity (docs/learning.md).
//
// Two detectors: Eigen's EIGEN_RUNTIME_NO_MALLOC check, turned into an
// exception here (eigen_assert is redefined before Eigen is included, and the
// target is built with -UNDEBUG), and a global operator new that counts
// calls while a step runs (catches std containers and strings).
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <vector>

#define eigen_assert(x)                                             \
  do {                                                              \
    if (!(x)) throw std::runtime_error("eigen_assert failed: " #x); \
  } while (false)

#include <catch2/catch.hpp>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/no_noise.hpp"
#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "test_types.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
bool countNews = false;
long news = 0;
}  // namespace

// The counting operator new is left out under AddressSanitizer, whose own
// operator new/delete pairing checks would otherwise report the replacement's
// free() as a mismatch for blocks allocated elsewhere; Eigen's malloc check
// still runs there, and the plain builds count every operator new.
#if defined(__SANITIZE_ADDRESS__)
#define AEGSBFN_TEST_COUNT_NEW 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AEGSBFN_TEST_COUNT_NEW 0
#endif
#endif
#ifndef AEGSBFN_TEST_COUNT_NEW
#define AEGSBFN_TEST_COUNT_NEW 1
#endif

#if AEGSBFN_TEST_COUNT_NEW
// g++ cannot see that the replaced operator new returns malloc memory.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  if (countNews) ++news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

using namespace aegsbfn;

namespace {

/// Runs f with both detectors armed; returns the number of operator new calls.
template <class F>
long heapCallsDuring(F&& f) {
  news = 0;
  countNews = true;
  Eigen::internal::set_is_malloc_allowed(false);
  try {
    f();
  } catch (...) {
    Eigen::internal::set_is_malloc_allowed(true);
    countNews = false;
    throw;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  countNews = false;
  return news;
}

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
  Agent agent(ActorCriticParams{}, typename Agent::ActorNetwork(shape, 3),
              typename Agent::CriticNetwork(shape), {}, {}, {}, RandomStream(1));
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
