// S16: a guarded control period (SafetyGuard + ControlLoop, 20 joints,
// LoopbackJoints) allocates no heap memory after warm-up, on the write path
// and on the hold path.
//
// Two detectors: Eigen's EIGEN_RUNTIME_NO_MALLOC check, turned into an
// exception here (eigen_assert is redefined before Eigen is included, and the
// target is built with -UNDEBUG), and a replaced global operator new that
// counts calls while the periods run (std containers and strings).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#define eigen_assert(x)                                             \
  do {                                                              \
    if (!(x)) throw std::runtime_error("eigen_assert failed: " #x); \
  } while (false)

#include <catch2/catch.hpp>

#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "this test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
bool countNews = false;
long news = 0;
}  // namespace

// Left out under AddressSanitizer (its new/delete pairing check would flag the
// replacement's free() of blocks allocated elsewhere); Eigen's check still runs.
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

TEST_CASE("S16: the guarded control period allocates nothing after warm-up (20 joints)",
          "[hardware][loop][S16]") {
  using namespace std::chrono_literals;
  constexpr int n = 20;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(std::string(1, 'j').append(std::to_string(i)));
  aegsbfn::SafetyGuardParams p;
  p.lower = Eigen::VectorXd::Constant(n, -1.5);
  p.upper = Eigen::VectorXd::Constant(n, 1.5);
  p.startWindow = 0.05;
  p.rampVelocity = 1.0;
  aegsbfn::SafetyGuard<aegsbfn::LoopbackJoints> guard(aegsbfn::LoopbackJoints(names, 0.01), p);
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  aegsbfn::FakeLoopClock clock;
  aegsbfn::ControlLoop loop(guard, clock);
  loop.start();
  std::uint64_t k = 0;
  auto policy = [&](const aegsbfn::JointState& s, aegsbfn::JointCommand& c) {
    clock.advance(1ms);
    ++k;
    for (int i = 0; i < n; ++i)
      c.positions[i] = 0.5 * std::sin(0.01 * double(k) + i) + 0.01 * s.positions[i];
    return k % 97 != 0;  // now and then no command: the hold path
  };
  auto advance = [&] { guard.hardware().advance(); };
  for (int j = 0; j < 400; ++j) loop.runPeriod(policy, advance);
  REQUIRE(guard.mode() == aegsbfn::GuardMode::Running);

  news = 0;
  countNews = true;
  Eigen::internal::set_is_malloc_allowed(false);
  bool threw = false;
  try {
    for (int j = 0; j < 10000; ++j) loop.runPeriod(policy, advance);
  } catch (const std::exception&) {
    threw = true;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  countNews = false;
  CHECK_FALSE(threw);
  CHECK(news == 0);
  CHECK(guard.mode() == aegsbfn::GuardMode::Running);
  CHECK(guard.counters().staleCommands > 100);
  CHECK(loop.stats().periods == 10400);

  // The detectors work: a period that resizes a vector is caught.
  countNews = true;
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_THROWS(Eigen::VectorXd(n + 1).setZero());
  Eigen::internal::set_is_malloc_allowed(true);
  std::vector<int>* v = new std::vector<int>(3);
  countNews = false;
  delete v;
#if AEGSBFN_TEST_COUNT_NEW
  CHECK(news >= 1);
#endif
}
