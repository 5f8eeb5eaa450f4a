// SafetyGuard and CommandLimiter: the reliability tests S1-S7 and S9-S14
// (docs/hardware.md, "The reliability tests"), each asserting its criterion.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/hardware/command_limiter.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "scripted_joints.hpp"
#include "test_types.hpp"

using aegsbfn::CommandLimiter;
using aegsbfn::GuardFault;
using aegsbfn::GuardMode;
using aegsbfn::HardwareStatusCode;
using aegsbfn::JointCommand;
using aegsbfn::JointState;
using aegsbfn::LimitCounts;
using aegsbfn::SafetyGuard;
using aegsbfn::SafetyGuardParams;
using aegsbfn::test::ScriptedJoints;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SafetyGuardParams threeJointParams() {
  SafetyGuardParams p;
  p.lower = Eigen::Vector3d(-1.0, 0.0, -0.5);
  p.upper = Eigen::Vector3d(1.0, 2.0, 0.5);
  p.startWindow = 0.0;
  return p;
}

JointCommand command(const Eigen::VectorXd& q) {
  JointCommand c;
  c.positions = q;
  return c;
}

bool sameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Configures, activates and brings the guard to Running, stationary at q.
void startAt(SafetyGuard<ScriptedJoints>& guard, const Eigen::Vector3d& q) {
  guard.hardware().reading.positions = q;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  JointState s;
  for (int k = 0; k < 3; ++k) {
    REQUIRE(guard.read(s));
    REQUIRE(guard.write(command(q)));
  }
  REQUIRE(guard.mode() == GuardMode::Running);
  REQUIRE(guard.lastOutput() == Eigen::VectorXd(q));
}

// One period: read, then write the command.
aegsbfn::HardwareStatus period(SafetyGuard<ScriptedJoints>& guard, const Eigen::VectorXd& q) {
  JointState s;
  guard.read(s);
  return guard.write(command(q));
}

}  // namespace

TEST_CASE("S1: a non-finite reading latches safe-hold in the same period",
          "[hardware][guard][S1]") {
  for (const double bad : {kNaN, kInf, -kInf}) {
    INFO("reading " << bad);
    SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
    const Eigen::Vector3d q0(0.1, 0.5, 0.0);
    startAt(guard, q0);
    guard.hardware().reading.positions[1] = bad;
    JointState s;
    CHECK(guard.read(s));
    CHECK(guard.mode() == GuardMode::SafeHold);
    CHECK(guard.latchedFault() == GuardFault::NonFiniteState);
    CHECK(guard.counters().nonFiniteStates == 1);
    CHECK(s.positions == Eigen::VectorXd(q0));  // the last good state, not the bad one
    const std::size_t before = guard.hardware().writes.size();
    CHECK(guard.write(command(Eigen::Vector3d(0.102, 0.5, 0.0))).code == HardwareStatusCode::Held);
    REQUIRE(guard.hardware().writes.size() == before + 1);
    CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));
    // Readings are good again, the policy keeps asking to move: still latched.
    guard.hardware().reading.positions = q0;
    for (int k = 0; k < 1000; ++k) {
      REQUIRE(period(guard, Eigen::Vector3d(0.102, 0.5, 0.002)).code == HardwareStatusCode::Held);
      REQUIRE(guard.hardware().writes.back() == Eigen::VectorXd(q0));
      REQUIRE(guard.mode() == GuardMode::SafeHold);
    }
    CHECK(guard.counters().nonFiniteStates == 1);
    CHECK(guard.counters().safeHoldLatches == 1);
  }
}

TEST_CASE("S2: a non-finite policy command is replaced by the hold, latched and logged",
          "[hardware][guard][S2]") {
  for (const double bad : {kNaN, kInf, -kInf}) {
    INFO("command " << bad);
    SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
    const Eigen::Vector3d q0(0.1, 0.5, 0.0);
    startAt(guard, q0);
    JointState s;
    guard.read(s);
    const std::uint64_t at = guard.period();
    CHECK(guard.write(command(Eigen::Vector3d(0.101, 0.5, bad))).code == HardwareStatusCode::Held);
    CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));  // no clamp to a limit
    CHECK(guard.mode() == GuardMode::SafeHold);
    CHECK(guard.latchedFault() == GuardFault::NonFiniteCommand);
    CHECK(guard.counters().nonFiniteCommands == 1);
    REQUIRE(guard.faultLog().size() == 1);
    CHECK(guard.faultLog()[0].fault == GuardFault::NonFiniteCommand);
    CHECK(guard.faultLog()[0].joint == 2);
    CHECK(guard.faultLog()[0].period == at);
    CHECK(sameBits(guard.faultLog()[0].value, bad));
    CHECK(period(guard, Eigen::Vector3d(0.101, 0.5, 0.0)).code == HardwareStatusCode::Held);
    CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));
  }
}

TEST_CASE("S3: 10^4 seeded commands stay inside the limits, inside ones bit-identical",
          "[hardware][guard][S3]") {
  aegsbfn::RandomStream rng(aegsbfn::test::testSeed(3));
  SafetyGuardParams p = threeJointParams();
  p.maxVelocity = 1e12;  // position limits alone
  p.maxAcceleration = 1e15;
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, p);
  startAt(guard, Eigen::Vector3d(0.0, 1.0, 0.0));
  const double m = p.positionMargin;
  int inside = 0, outside = 0;
  for (int k = 0; k < 10000; ++k) {
    Eigen::Vector3d q;
    for (int i = 0; i < 3; ++i) {
      const double r = rng.uniform();
      q[i] = r < 0.05   ? 1e300
             : r < 0.1  ? -1e300
             : r < 0.15 ? p.upper[i] - m  // exactly on the shrunk limit
                        : rng.uniform(p.lower[i] - 0.5, p.upper[i] + 0.5);
    }
    REQUIRE(period(guard, q));
    const Eigen::VectorXd& out = guard.hardware().writes.back();
    for (int i = 0; i < 3; ++i) {
      INFO("command " << k << " joint " << i << " target " << q[i] << " output " << out[i]);
      REQUIRE(out[i] >= p.lower[i] + m);
      REQUIRE(out[i] <= p.upper[i] - m);
      if (q[i] >= p.lower[i] + m && q[i] <= p.upper[i] - m) {
        REQUIRE(sameBits(out[i], q[i]));
        ++inside;
      } else {
        ++outside;
      }
    }
  }
  CHECK(guard.counters().positionClamps == static_cast<std::uint64_t>(outside));
  CHECK(guard.counters().velocityLimits + guard.counters().accelerationLimits == 0);
  CHECK(inside > 15000);
  CHECK(outside > 6000);
}

TEST_CASE("S4: rate limits hold on random sequences, a sequence within them is unchanged",
          "[hardware][guard][S4]") {
  const std::uint64_t seed = aegsbfn::test::testSeed(4);
  aegsbfn::RandomStream rng(seed);
  const Eigen::Vector3d lo(-1.0, 0.0, -0.5), hi(1.0, 2.0, 0.5);
  const Eigen::Vector3d vmax(2.0, 1.0, 3.0), amax(40.0, 20.0, 60.0);
  const CommandLimiter limiter(lo, hi, vmax, amax);
  const double T = 0.01, eps = 1e-12;
  Eigen::VectorXd q = Eigen::Vector3d(0.0, 1.0, 0.0), v = Eigen::VectorXd::Zero(3), out;
  LimitCounts counts;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Vector3d target;
    for (int i = 0; i < 3; ++i)
      target[i] =
          rng.uniform() < 0.3 ? rng.uniform(lo[i] - 1.0, hi[i] + 1.0) : q[i] + rng.normal() * 0.01;
    REQUIRE(limiter.limit(target, q, v, T, kInf, out, counts));
    for (int i = 0; i < 3; ++i) {
      const double dq = out[i] - q[i];
      INFO("step " << k << " joint " << i);
      REQUIRE(std::abs(dq) <= vmax[i] * T + eps);
      REQUIRE(std::abs(dq - v[i] * T) <= amax[i] * T * T + eps);
      REQUIRE(out[i] >= lo[i]);
      REQUIRE(out[i] <= hi[i]);
    }
    v = (out - q) / T;
    q = out;
  }
  CHECK(counts.velocity > 0);
  CHECK(counts.acceleration > 0);
  CHECK(counts.position > 0);

  // A smooth sequence inside every limit passes through bit-identical.
  SafetyGuardParams p = threeJointParams();
  p.jointMaxVelocity = vmax;
  p.jointMaxAcceleration = amax;
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, p);
  const Eigen::Vector3d centre(0.0, 1.0, 0.0);
  startAt(guard, centre);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * T;
    const Eigen::Vector3d target =
        centre + Eigen::Vector3d(0.3 * (1 - std::cos(3.0 * t)), 0.2 * (1 - std::cos(2.0 * t)),
                                 -0.2 * (1 - std::cos(4.0 * t)));
    REQUIRE(period(guard, target));
    for (int i = 0; i < 3; ++i) {
      INFO("step " << k << " joint " << i << " target " << target[i] << " output "
                   << guard.hardware().writes.back()[i]);
      REQUIRE(sameBits(guard.hardware().writes.back()[i], target[i]));
    }
  }
  CHECK(guard.counters().interventions() == 0);
}

TEST_CASE("S5: a period T <= 0 or NaN is an error, the guard holds without dividing",
          "[hardware][guard][S5]") {
  const CommandLimiter limiter(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1),
                               Eigen::Vector2d(2, 2), Eigen::Vector2d(40, 40));
  Eigen::VectorXd out = Eigen::Vector2d(7.0, 7.0);
  LimitCounts counts;
  for (const double T : {0.0, -0.01, kNaN, kInf}) {
    INFO("T = " << T);
    CHECK(limiter
              .limit(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), T,
                     kInf, out, counts)
              .code == HardwareStatusCode::InvalidPeriod);
    CHECK(out == Eigen::Vector2d(7.0, 7.0));
  }

  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  startAt(guard, q0);
  CHECK(guard.setPeriod(0.0).code == HardwareStatusCode::InvalidPeriod);
  CHECK(guard.mode() == GuardMode::SafeHold);
  CHECK(guard.latchedFault() == GuardFault::InvalidPeriod);
  CHECK(period(guard, Eigen::Vector3d(0.2, 0.5, 0.0)).code == HardwareStatusCode::Held);
  CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));
  CHECK(guard.setPeriod(kNaN).code == HardwareStatusCode::InvalidPeriod);
  CHECK(guard.counters().invalidPeriods == 2);
  JointState s;
  CHECK(guard.reset(s).code == HardwareStatusCode::InvalidPeriod);
  CHECK(guard.setPeriod(0.01));
  CHECK(guard.reset(s));
}

TEST_CASE("S6: a stale command holds after 2 periods and latches after 10, on the fake clock",
          "[hardware][guard][S6]") {
  using namespace std::chrono_literals;
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  aegsbfn::FakeLoopClock clock;
  aegsbfn::ControlLoop loop(guard, clock);
  loop.start();
  int fresh = 20;  // the policy answers 20 periods, then stops
  std::chrono::nanoseconds lastFresh{-1}, holding{-1}, latched{-1};
  auto policy = [&](const JointState&, JointCommand& c) {
    clock.advance(1ms);
    if (fresh-- <= 0) return false;
    lastFresh = clock.now();
    c.positions = q0;
    return true;
  };
  for (int k = 0; k < 40; ++k) {
    loop.runPeriod(policy);
    if (holding.count() < 0 && guard.mode() == GuardMode::Holding) holding = clock.now() - 1ms;
    if (latched.count() < 0 && guard.mode() == GuardMode::SafeHold) latched = clock.now() - 1ms;
  }
  CHECK(holding - (lastFresh - 1ms) == 20ms);
  CHECK(latched - (lastFresh - 1ms) == 100ms);
  CHECK(guard.latchedFault() == GuardFault::StaleCommand);
  CHECK(guard.counters().staleCommands == 20);
  CHECK(guard.counters().staleCommandHolds == 8);  // ages 2..9
  CHECK(loop.stats().policyMisses == 20);
  CHECK(loop.stats().missedPeriods == 0);
}

TEST_CASE("S6: a policy that resumes before the latch leaves the hold", "[hardware][guard][S6]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  startAt(guard, q0);
  JointState s;
  for (int k = 0; k < 9; ++k) {
    guard.read(s);
    guard.hold();
  }
  CHECK(guard.mode() == GuardMode::Holding);
  CHECK(period(guard, q0));
  CHECK(guard.mode() == GuardMode::Running);
}

TEST_CASE("S7: one stale read is tolerated, maxStaleReads in a row latch",
          "[hardware][guard][S7]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  startAt(guard, q0);
  auto& dev = guard.hardware();
  JointState s;
  // A failed read: the last state is reused and the new target is not taken.
  dev.failRead = true;
  CHECK(guard.read(s).code == HardwareStatusCode::Timeout);
  CHECK(s.positions == Eigen::VectorXd(q0));
  CHECK(guard.write(command(Eigen::Vector3d(0.102, 0.5, 0.0))).code == HardwareStatusCode::Held);
  CHECK(dev.writes.back() == Eigen::VectorXd(q0));
  CHECK(guard.counters().staleReads == 1);
  CHECK(guard.counters().failedReads == 1);
  CHECK(guard.mode() == GuardMode::Running);
  dev.failRead = false;
  CHECK(period(guard, q0));
  // A timestamp that does not advance counts as stale; two in a row are tolerated.
  dev.freezeClock = true;
  for (int k = 0; k < 2; ++k) {
    CHECK(period(guard, Eigen::Vector3d(0.102, 0.5, 0.0)).code == HardwareStatusCode::Held);
    CHECK(guard.mode() == GuardMode::Running);
  }
  CHECK(guard.counters().staleReads == 3);
  CHECK(guard.counters().failedReads == 1);
  // The third in a row (maxStaleReads = 3) latches.
  guard.read(s);
  CHECK(guard.mode() == GuardMode::SafeHold);
  CHECK(guard.latchedFault() == GuardFault::StaleReads);
  CHECK(guard.counters().staleReads == 4);
}

TEST_CASE("S9: the start is bumpless, commands in the start window are rejected, the ramp is slow",
          "[hardware][guard][S9]") {
  SafetyGuardParams p = threeJointParams();
  p.startWindow = 0.25;
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, p);
  const Eigen::Vector3d q0(0.3, 1.0, 0.1), target(0.5, 1.2, -0.1);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  auto& writes = guard.hardware().writes;
  for (int k = 0; k < 25; ++k) CHECK(period(guard, target).code == HardwareStatusCode::Held);
  REQUIRE(writes.size() == 25);
  CHECK(writes.front() == Eigen::VectorXd(q0));  // bumpless: the measured position
  for (const auto& w : writes) CHECK(w == Eigen::VectorXd(q0));
  CHECK(guard.counters().startRejections == 25);
  CHECK(guard.mode() == GuardMode::Starting);
  int k = 0;
  for (; k < 300 && guard.mode() != GuardMode::Running; ++k) {
    REQUIRE(period(guard, target));
    const Eigen::VectorXd step = writes.back() - writes[writes.size() - 2];
    REQUIRE(step.cwiseAbs().maxCoeff() <= p.rampVelocity * p.period + 1e-12);
  }
  CHECK(guard.mode() == GuardMode::Running);
  CHECK(writes.back() == Eigen::VectorXd(target));
  CHECK(k >= 40);  // 0.2 rad at 0.5 rad/s
  CHECK(guard.counters().rampLimits > 0);
  CHECK(guard.counters().interventions() == 0);
}

TEST_CASE("S10: after a fault only reset() with fresh valid state resumes, through the ramp",
          "[hardware][guard][S10]") {
  SafetyGuardParams p = threeJointParams();
  p.startWindow = 0.05;
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, p);
  const Eigen::Vector3d q0(0.1, 0.5, 0.0), target(0.2, 0.5, 0.0);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  for (int k = 0; k < 5; ++k) period(guard, q0);
  REQUIRE(period(guard, q0));
  guard.requestEStop();
  CHECK(period(guard, target).code == HardwareStatusCode::Held);
  // Reconnecting does not resume; nor does a new policy.
  REQUIRE(guard.deactivate());
  REQUIRE(guard.activate());
  CHECK(guard.mode() == GuardMode::SafeHold);
  for (int k = 0; k < 50; ++k) CHECK(period(guard, target).code == HardwareStatusCode::Held);
  CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));
  // reset() refuses a non-advancing and a non-finite reading.
  JointState s;
  guard.hardware().freezeClock = true;
  CHECK(guard.reset(s).code == HardwareStatusCode::Held);
  guard.hardware().freezeClock = false;
  guard.hardware().reading.positions[0] = kNaN;
  const auto refused = guard.reset(s);
  CHECK(refused.code == HardwareStatusCode::Held);
  CHECK(refused.detail == "SafetyGuard: reset() refused, reading of joint 0 is nan");
  CHECK(guard.mode() == GuardMode::SafeHold);
  guard.hardware().reading.positions = q0;
  REQUIRE(guard.reset(s));
  CHECK(guard.mode() == GuardMode::Starting);
  CHECK(guard.counters().resets == 1);
  // Back through the start: the measured position first, rejections, the ramp.
  const std::size_t first = guard.hardware().writes.size();
  CHECK(guard.write(command(target)).code == HardwareStatusCode::Held);
  CHECK(guard.hardware().writes[first] == Eigen::VectorXd(q0));
  for (int k = 0; k < 4; ++k) CHECK(period(guard, target).code == HardwareStatusCode::Held);
  CHECK(period(guard, target));
  CHECK(guard.mode() == GuardMode::Ramping);
}

TEST_CASE("S11: a reflex trips after N over-threshold periods, not after N-1",
          "[hardware][guard][S11]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  startAt(guard, q0);
  auto& dev = guard.hardware();
  for (int run = 0; run < 3; ++run) {  // N-1 = 2 samples, then a normal one
    dev.reading.velocities[1] = run % 2 ? -6.5 : 6.5;
    CHECK(period(guard, q0));
    CHECK(period(guard, q0));
    dev.reading.velocities[1] = 0.0;
    CHECK(period(guard, q0));
  }
  CHECK(guard.mode() == GuardMode::Running);
  CHECK(guard.counters().reflexTrips == 0);
  dev.reading.velocities[1] = 6.5;
  CHECK(period(guard, q0));
  CHECK(period(guard, q0));
  JointState s;
  guard.read(s);  // the third sample latches in its own period
  CHECK(guard.mode() == GuardMode::SafeHold);
  CHECK(guard.latchedFault() == GuardFault::Reflex);
  CHECK(guard.faultLog()[0].joint == 1);
  CHECK(guard.write(command(q0)).code == HardwareStatusCode::Held);
  CHECK(guard.counters().reflexTrips == 1);
}

TEST_CASE("S12: an e-stop from another thread makes the next write the hold, idempotent",
          "[hardware][guard][S12]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  const Eigen::Vector3d q0(0.1, 0.5, 0.0);
  startAt(guard, q0);
  JointState s;
  guard.read(s);
  std::thread([&] { guard.requestEStop(); }).join();  // mid-period
  CHECK(guard.write(command(Eigen::Vector3d(0.102, 0.5, 0.0))).code == HardwareStatusCode::Held);
  CHECK(guard.hardware().writes.back() == Eigen::VectorXd(q0));
  CHECK(guard.latchedFault() == GuardFault::EStop);
  std::thread([&] { guard.requestEStop(); }).join();
  for (int k = 0; k < 100; ++k)
    CHECK(period(guard, Eigen::Vector3d(0.102, 0.5, 0.0)).code == HardwareStatusCode::Held);
  CHECK(guard.counters().estops == 1);
  CHECK(guard.counters().safeHoldLatches == 1);
  CHECK(guard.mode() == GuardMode::SafeHold);

  // Requests racing a running loop (the TSan job's case).
  SafetyGuard<ScriptedJoints> raced(ScriptedJoints{}, threeJointParams());
  startAt(raced, q0);
  std::atomic<bool> go{false};
  std::thread requester([&] {
    while (!go.load()) std::this_thread::yield();
    for (int k = 0; k < 100; ++k) raced.requestEStop();
  });
  go = true;
  for (int k = 0; k < 2000; ++k) period(raced, q0);
  requester.join();
  period(raced, q0);
  CHECK(raced.mode() == GuardMode::SafeHold);
  CHECK(raced.counters().estops == 1);
}

TEST_CASE("S14: every clamp, rate limit and hold is counted, once per injected violation",
          "[hardware][guard][S14]") {
  SafetyGuardParams p = threeJointParams();
  p.maxAcceleration = 1e6;  // velocity violations only
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, p);
  const double top = p.upper[0] - p.positionMargin;
  startAt(guard, Eigen::Vector3d(top, 0.5, 0.0));
  aegsbfn::RandomStream rng(aegsbfn::test::testSeed(14));
  JointState s;
  int clamps = 0, fast = 0, misses = 0;
  for (int k = 0; k < 600; ++k) {
    Eigen::VectorXd q = guard.lastOutput();
    const auto kind = rng.below(4);
    if (kind == 0) {
      q[0] = top + 0.1;  // beyond the limit, already at it
      ++clamps;
    } else if (kind == 1) {
      q[1] += q[1] > 1.0 ? -0.05 : 0.05;  // 5 rad/s > 2 rad/s
      ++fast;
    } else if (kind == 2) {
      guard.read(s);
      guard.hold();
      ++misses;
      continue;
    }
    period(guard, q);
    period(guard, guard.lastOutput());  // a valid command: nothing left to limit
  }
  const auto& c = guard.counters();
  CHECK(c.positionClamps == static_cast<std::uint64_t>(clamps));
  // After a hold the guard resumes through the ramp: a violation there is a ramp limit.
  CHECK(c.velocityLimits + c.rampLimits == static_cast<std::uint64_t>(fast));
  CHECK(c.velocityLimits > c.rampLimits);
  CHECK(c.staleCommands == static_cast<std::uint64_t>(misses));
  CHECK(c.accelerationLimits == 0);
  CHECK(c.safeHoldLatches == 0);
  // The counters are the columns of the per-episode CSV.
  const std::string header = aegsbfn::SafetyCounters::csvHeader();
  CHECK(header.rfind("periods,non_finite_states,non_finite_commands,invalid_commands,position_"
                     "clamps,velocity_limits,",
                     0) == 0);
  const std::string row = c.csvRow();
  // (Built with append: g++ 12 warns falsely (-Wrestrict) on "," + std::string&&.)
  std::string expected = ",";
  expected.append(std::to_string(clamps)).append(",");
  expected.append(std::to_string(c.velocityLimits)).append(",");
  CHECK(row.find(expected) != std::string::npos);
  CHECK(std::count(header.begin(), header.end(), ',') == std::count(row.begin(), row.end(), ','));
}

TEST_CASE("SafetyGuard rejects bad parameters in one message", "[hardware][guard]") {
  SafetyGuardParams p = threeJointParams();
  p.upper = Eigen::Vector2d(1, 1);
  p.maxVelocity = -1.0;
  p.staleLatchPeriods = 1;
  CHECK_THROWS_WITH(
      SafetyGuard<ScriptedJoints>(ScriptedJoints{}, p),
      "SafetyGuard: expected 3 lower and upper limits, got 3/2; maxVelocity must be "
      "finite and > 0, got -1; staleLatchPeriods must be >= staleHoldPeriods (2), got 1");
  p = threeJointParams();
  p.positionMargin = 0.75;
  CHECK_THROWS_WITH(
      SafetyGuard<ScriptedJoints>(ScriptedJoints{}, p),
      "SafetyGuard: joint 2 (ankle): limits [-0.5, 0.5] leave no room inside a margin of 0.75");
}

TEST_CASE("SafetyGuard writes nothing before a good reading and refuses calls out of order",
          "[hardware][guard]") {
  SafetyGuard<ScriptedJoints> guard(ScriptedJoints{}, threeJointParams());
  JointState s;
  CHECK(guard.read(s).code == HardwareStatusCode::NotConfigured);
  REQUIRE(guard.configure());
  CHECK(guard.write(command(Eigen::Vector3d::Zero())).code == HardwareStatusCode::NotActive);
  REQUIRE(guard.activate());
  guard.hardware().failRead = true;
  guard.read(s);
  CHECK(guard.write(command(Eigen::Vector3d::Zero())).code == HardwareStatusCode::Held);
  CHECK(guard.hardware().writes.empty());
}
