// ControlLoop on a fake clock: deadline accounting (S8), a throwing policy
// (S13). S16 (no allocation per period) is in test_no_malloc.cpp.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "scripted_joints.hpp"

using namespace std::chrono_literals;
using aegsbfn::ControlLoop;
using aegsbfn::FakeLoopClock;
using aegsbfn::GuardFault;
using aegsbfn::GuardMode;
using aegsbfn::JointCommand;
using aegsbfn::JointState;
using aegsbfn::SafetyGuard;
using aegsbfn::SafetyGuardParams;
using aegsbfn::test::ScriptedJoints;

namespace {

SafetyGuardParams threeJointParams() {
  SafetyGuardParams p;
  p.lower = Eigen::Vector3d(-1.0, 0.0, -0.5);
  p.upper = Eigen::Vector3d(1.0, 2.0, 0.5);
  p.startWindow = 0.0;
  return p;
}

}  // namespace

TEST_CASE("S8: one 35 ms step misses exactly 3 release points, with no catch-up burst",
          "[hardware][loop][S8]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  FakeLoopClock clock;
  ControlLoop loop(guard, clock, {.period = 10ms, .maxOverrunLevel = 3});
  loop.start();
  std::vector<std::chrono::nanoseconds> starts;
  int k = 0;
  auto policy = [&](const JointState&, JointCommand& c) {
    starts.push_back(clock.now());
    clock.advance(k++ == 3 ? 35ms : 1ms);
    c.positions = q0;
    return true;
  };
  for (int j = 0; j < 8; ++j) loop.runPeriod(policy);
  const auto& st = loop.stats();
  CHECK(st.missedPeriods == 3);  // +40, +50 and +60 ms passed while period 3 ran
  CHECK(st.latePeriods == 1);
  CHECK(st.maxLateness == 25ms);
  CHECK(st.durationHistogram[1] == 7);   // 1 ms = 0.1 T
  CHECK(st.durationHistogram[30] == 1);  // 35 ms: the last bin (>= 3 T)
  const std::vector<std::chrono::nanoseconds> expected{0ms,  10ms, 20ms, 30ms,
                                                       70ms, 80ms, 90ms, 100ms};
  CHECK(starts == expected);  // one command per period: nothing between 65 and 70 ms
  CHECK(guard.hardware().writes.size() == 8);
  CHECK(guard.mode() == GuardMode::Running);
  CHECK(st.overrunLevel == 0);  // leaked back after the single overrun
}

TEST_CASE("S8: M overruns in a row latch safe-hold, M-1 do not", "[hardware][loop][S8]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  FakeLoopClock clock;
  ControlLoop loop(guard, clock, {.period = 10ms, .maxOverrunLevel = 3});
  loop.start();
  const std::vector<int> late{0, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 1, 1, 1, 0};
  std::size_t k = 0;
  std::vector<GuardMode> modes;
  auto policy = [&](const JointState&, JointCommand& c) {
    clock.advance(late[k++] ? 12ms : 2ms);
    c.positions = q0;
    return true;
  };
  for (std::size_t j = 0; j < late.size(); ++j) {
    loop.runPeriod(policy);
    modes.push_back(guard.mode());
  }
  CHECK(modes[7] == GuardMode::Running);    // two in a row: level 2
  CHECK(modes[12] == GuardMode::Running);   // leaked back to 0, two more: level 2
  CHECK(modes[13] == GuardMode::SafeHold);  // the third in a row: level 3
  CHECK(guard.latchedFault() == GuardFault::Overrun);
  CHECK(loop.stats().overrunLatches == 1);
  CHECK(loop.stats().missedPeriods == 7);
}

TEST_CASE("S13: a policy that throws is caught at the loop, which latches safe-hold",
          "[hardware][loop][S13]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  FakeLoopClock clock;
  ControlLoop loop(guard, clock);
  loop.start();
  int k = 0;
  auto policy = [&](const JointState&, JointCommand& c) -> bool {
    if (++k == 5) throw std::runtime_error("actor: a network returned garbage");
    if (k == 7) throw 42;  // not even an exception type
    c.positions = q0 + Eigen::Vector3d(0.001 * k, 0.0, 0.0);
    return true;
  };
  for (int j = 0; j < 10; ++j) REQUIRE_NOTHROW(loop.runPeriod(policy));
  CHECK(loop.stats().policyExceptions == 2);
  CHECK(guard.mode() == GuardMode::SafeHold);
  CHECK(guard.latchedFault() == GuardFault::PolicyException);
  const auto& w = guard.hardware().writes;
  REQUIRE(w.size() == 10);
  for (std::size_t j = 4; j < w.size(); ++j) CHECK(w[j] == w[3]);  // held from period 5 on
}

TEST_CASE("ControlLoop rejects a bad period in one message", "[hardware][loop]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  FakeLoopClock clock;
  CHECK_THROWS_WITH(
      ControlLoop(guard, clock, {.period = 0ms, .maxOverrunLevel = 0}),
      "ControlLoop: period must be > 0 ns, got 0; maxOverrunLevel must be >= 1, got 0");
}
