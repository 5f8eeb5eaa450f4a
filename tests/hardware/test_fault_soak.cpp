// S15: a 10^5-period soak of SafetyGuard + ControlLoop on LoopbackJoints
// behind FaultInjectingJoints (seeded schedule), with a policy that sends
// NaN, wild and missing commands. Every injected fault is found in the
// guard's counters; the command stream keeps the position and rate limits
// (S3/S4) throughout. Runs in CI's sanitizer build.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/fault_injecting_joints.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "test_types.hpp"

using namespace std::chrono_literals;
using aegsbfn::FaultInjectingJoints;
using aegsbfn::GuardMode;
using aegsbfn::InjectedFault;
using aegsbfn::LoopbackJoints;

TEST_CASE("S15: 10^5 periods with seeded faults, every fault accounted for, S3/S4 throughout",
          "[hardware][soak][S15]") {
  const std::uint64_t seed = aegsbfn::test::testSeed(15);
  constexpr int n = 6;
  constexpr std::uint64_t periods = 100000;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(std::string(1, 'j').append(std::to_string(i)));
  aegsbfn::SafetyGuardParams p;
  p.lower = (Eigen::VectorXd(n) << -1.0, 0.0, -0.5, -2.0, -0.1, -1.5).finished();
  p.upper = (Eigen::VectorXd(n) << 1.0, 2.0, 0.5, 0.3, 0.1, 1.5).finished();
  p.startWindow = 0.05;
  p.rampVelocity = 1.0;
  aegsbfn::FaultScheduleParams f;
  f.seed = seed;
  f.calls = periods;
  using Injector = FaultInjectingJoints<LoopbackJoints>;
  aegsbfn::SafetyGuard<Injector> guard(Injector(LoopbackJoints(names, 0.01), f), p);
  Injector& injector = guard.hardware();
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  aegsbfn::FakeLoopClock clock;
  aegsbfn::ControlLoop loop(guard, clock);
  loop.start();

  aegsbfn::RandomStream rng(seed, 1);
  std::uint64_t nanCommands = 0, misses = 0, missRun = 0, k = 0;
  auto policy = [&](const aegsbfn::JointState&, aegsbfn::JointCommand& c) {
    ++k;
    if (missRun > 0) {
      --missRun;
      ++misses;
      return false;
    }
    if (rng.uniform() < 0.003) {
      missRun = rng.below(12);
      ++misses;
      return false;
    }
    for (int i = 0; i < n; ++i) {
      const double mid = 0.5 * (p.lower[i] + p.upper[i]), half = 0.5 * (p.upper[i] - p.lower[i]);
      c.positions[i] = mid + 1.2 * half * std::sin(0.002 * double(k) * (i + 1));
    }
    const double r = rng.uniform();
    const auto j = static_cast<Eigen::Index>(rng.below(n));
    if (r < 0.001) {
      c.positions[j] = std::numeric_limits<double>::quiet_NaN();
      ++nanCommands;
    } else if (r < 0.011) {
      c.positions[j] = rng.uniform() < 0.5 ? 1e300 : -1e300;
    } else if (r < 0.03) {
      c.positions[j] = rng.uniform(p.lower[j] - 1.0, p.upper[j] + 1.0);
    }
    return true;
  };

  const double T = p.period, m = p.positionMargin, eps = 1e-12;
  Eigen::VectorXd prev = Eigen::VectorXd::Zero(n), prevVelocity = Eigen::VectorXd::Zero(n);
  bool segment = false;  // a previous output in this segment (segments start at resets)
  std::uint64_t writes = 0, failedWrites = 0, resetsAsked = 0, heldPeriods = 0, s3 = 0, s4 = 0;
  auto afterWrite = [&] {
    injector.inner().advance();
    if (injector.writes() != writes) {  // a command went to the device
      writes = injector.writes();
      const Eigen::VectorXd& cmd = injector.lastCommand();
      for (int i = 0; i < n; ++i)
        if (!(cmd[i] >= p.lower[i] + m && cmd[i] <= p.upper[i] - m)) ++s3;
    }
    if (guard.counters().failedWrites != failedWrites) {
      failedWrites = guard.counters().failedWrites;
      return;
    }
    const Eigen::VectorXd& out = guard.lastOutput();
    if (segment)
      for (int i = 0; i < n; ++i) {
        const double v = (out[i] - prev[i]) / T;
        if (std::abs(v) > p.maxVelocity + eps / T) ++s4;
        if (std::abs(v - prevVelocity[i]) > p.maxAcceleration * T + eps / T) ++s4;
        prevVelocity[i] = v;
      }
    else
      prevVelocity.setZero();
    prev = out;
    segment = true;
  };

  for (std::uint64_t period = 0; period < periods; ++period) {
    if (guard.mode() == GuardMode::SafeHold && ++heldPeriods >= 30 &&
        injector.nextReadFault() == InjectedFault::None) {
      loop.requestReset();
      ++resetsAsked;
      heldPeriods = 0;
      const std::uint64_t resetsBefore = guard.counters().resets;
      loop.runPeriod(policy, afterWrite);
      REQUIRE(guard.counters().resets == resetsBefore + 1);
      segment = false;  // the output restarts from the measured position
      continue;
    }
    loop.runPeriod(policy, afterWrite);
  }

  const auto& c = guard.counters();
  const auto& injected = injector.injected();
  INFO(aegsbfn::SafetyCounters::csvHeader() << "\n" << c.csvRow());
  CHECK(s3 == 0);
  CHECK(s4 == 0);
  CHECK(c.periods == periods);
  CHECK(c.nonFiniteStates == injected[InjectedFault::NonFiniteReading]);
  CHECK(c.failedReads == injected[InjectedFault::DroppedRead]);
  CHECK(c.staleReads == injected[InjectedFault::DroppedRead] +
                            injected[InjectedFault::StuckReading] +
                            injected[InjectedFault::DelayedReading]);
  CHECK(c.failedWrites == injected[InjectedFault::DroppedWrite]);
  std::uint64_t trips = 0;
  for (const int run : injector.spikeRunsSoFar())
    trips += static_cast<std::uint64_t>(run / p.reflexPeriods);
  CHECK(c.reflexTrips == trips);
  CHECK(c.nonFiniteCommands == nanCommands);
  CHECK(c.staleCommands == misses);
  CHECK(c.resets == resetsAsked);
  CHECK(c.safeHoldLatches == c.resets + (guard.mode() == GuardMode::SafeHold ? 1 : 0));
  CHECK(c.invalidCommands == 0);
  CHECK(c.estops == 0);
  CHECK(loop.stats().policyMisses == misses);
  // The schedule exercised every kind of fault, many times.
  for (const InjectedFault kind :
       {InjectedFault::NonFiniteReading, InjectedFault::StuckReading, InjectedFault::DroppedRead,
        InjectedFault::DelayedReading, InjectedFault::VelocitySpike, InjectedFault::DroppedWrite,
        InjectedFault::DelayedWrite})
    CHECK(injected[kind] > 100);
  CHECK(injector.scheduledBursts() > 20);
  CHECK(trips > 50);
  CHECK(nanCommands > 20);
  CHECK(c.positionClamps > 1000);
  CHECK(c.resets > 100);
}
