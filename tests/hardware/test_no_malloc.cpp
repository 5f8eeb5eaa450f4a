// S16: a guarded control period (SafetyGuard + ControlLoop, 20 joints,
// LoopbackJoints) allocates no heap memory after warm-up, on the write path
// and on the hold path.
//
// Both detectors of heap_probe.hpp (Eigen's EIGEN_RUNTIME_NO_MALLOC check
// and a counting operator new) are armed while the periods run.
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "heap_probe.hpp"  // first: it redefines eigen_assert before Eigen

#include <catch2/catch.hpp>

#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"

using aegsbfn::test::heapCallsDuring;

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

  bool threw = false;
  long calls = -1;
  try {
    calls = heapCallsDuring([&] {
      for (int j = 0; j < 10000; ++j) loop.runPeriod(policy, advance);
    });
  } catch (const std::exception&) {
    threw = true;
  }
  CHECK_FALSE(threw);
  CHECK(calls == 0);
  CHECK(guard.mode() == aegsbfn::GuardMode::Running);
  CHECK(guard.counters().staleCommands > 100);
  CHECK(loop.stats().periods == 10400);

  // The detectors work: a period that resizes a vector is caught.
  CHECK_THROWS(heapCallsDuring([&] { Eigen::VectorXd(n + 1).setZero(); }));
  std::vector<int>* v = nullptr;
  const long vectorCalls = heapCallsDuring([&] { v = new std::vector<int>(3); });
  delete v;
#if AEGSBFN_TEST_COUNT_NEW
  CHECK(vectorCalls >= 1);
#else
  CHECK(vectorCalls == 0);
#endif
}
