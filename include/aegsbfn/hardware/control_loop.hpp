// aegsbfn/hardware/control_loop.hpp - ControlLoop, the fixed-period loop that
// runs a policy on a SafetyGuard: release at absolute times k T on an
// injectable clock, read, policy, write (or hold), deadline accounting
// (docs/hardware.md, "The control loop"). No paper equation; T is the
// paper's control period (10 ms in the stand-up task).
//
// Deadline rules. Period k is released at r_k. When its work ends at time e,
// every release point r_k + j T (j >= 1) with r_k + j T < e was missed; the
// count is added to missedPeriods and the next release is the first grid
// point after them, r_k + (missed + 1) T: the loop never runs the missed
// periods afterwards (no catch-up burst, at most one command per period).
// A leaky overrun level rises by one per late period and falls by one per
// period on time; when it reaches maxOverrunLevel the guard latches safe-hold
// (GuardFault::Overrun). An exception thrown by the policy is caught here,
// counted, and latches safe-hold (GuardFault::PolicyException); the period
// then writes the hold command.
//
// The policy is any callable bool(const JointState&, JointCommand&): it fills
// the command's positions (one per joint; the loop sizes them once) and
// returns false when it has no command for this period. Nothing is allocated
// per period once the guard and the policy are warm.
//
// Thread safety: one thread runs the loop; requestStop(), requestReset() and
// the guard's requestEStop() may be called from any thread.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <thread>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"

namespace aegsbfn {

/// A clock the loop can read and sleep on: monotonic nanoseconds.
template <class C>
concept LoopClock = requires(C& c, std::chrono::nanoseconds t) {
  { c.now() } -> std::same_as<std::chrono::nanoseconds>;
  c.sleepUntil(t);
};

/// The real clock: std::chrono::steady_clock (CLOCK_MONOTONIC on Linux).
struct SteadyLoopClock {
  [[nodiscard]] std::chrono::nanoseconds now() const noexcept {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::steady_clock::now().time_since_epoch());
  }
  void sleepUntil(std::chrono::nanoseconds t) const {
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(t)));
  }
};

/// A clock that moves only when told: sleepUntil(t) jumps to t (if later),
/// advance(d) adds d. For tests and as-fast-as-possible runs.
class FakeLoopClock {
 public:
  [[nodiscard]] std::chrono::nanoseconds now() const noexcept { return now_; }
  void sleepUntil(std::chrono::nanoseconds t) noexcept { now_ = std::max(now_, t); }
  void advance(std::chrono::nanoseconds d) noexcept { now_ += d; }

 private:
  std::chrono::nanoseconds now_{0};
};

static_assert(LoopClock<SteadyLoopClock>, "SteadyLoopClock must satisfy LoopClock");
static_assert(LoopClock<FakeLoopClock>, "FakeLoopClock must satisfy LoopClock");

struct ControlLoopParams {
  std::chrono::nanoseconds period{std::chrono::milliseconds(10)};  ///< T
  int maxOverrunLevel =
      3;  ///< leaky overrun level that latches safe-hold (M late periods in a row)
};

/// Deadline statistics. Histogram bin k counts periods whose work took
/// [k, k+1) tenths of T; the last bin holds everything from 3 T on.
struct LoopStats {
  static constexpr std::size_t histogramBins = 31;
  std::uint64_t periods = 0;                ///< periods run
  std::uint64_t missedPeriods = 0;          ///< release points passed while a period still ran
  std::uint64_t latePeriods = 0;            ///< periods whose work outlasted T
  std::uint64_t policyExceptions = 0;       ///< exceptions caught from the policy
  std::uint64_t policyMisses = 0;           ///< periods in which the policy returned false
  std::uint64_t overrunLatches = 0;         ///< safe-hold latches by the overrun level
  int overrunLevel = 0;                     ///< the leaky counter now
  std::chrono::nanoseconds maxLateness{0};  ///< max over periods of (work end - release - T), >= 0
  std::chrono::nanoseconds maxStartDelay{0};  ///< max over periods of (start - release)
  std::array<std::uint64_t, histogramBins> durationHistogram{};
};

template <class Guard, LoopClock Clock = SteadyLoopClock>
class ControlLoop {
 public:
  /// @param guard the guarded joints (not owned; outlives the loop)
  /// @param clock the clock (not owned)
  /// @param params period and overrun threshold
  ControlLoop(Guard& guard, Clock& clock, ControlLoopParams params = {})
      : guard_(guard), clock_(clock), params_(params) {
    ProblemList problems("ControlLoop");
    if (params_.period.count() <= 0)
      problems.add("period must be > 0 ns, got ", params_.period.count());
    if (params_.maxOverrunLevel < 1)
      problems.add("maxOverrunLevel must be >= 1, got ", params_.maxOverrunLevel);
    problems.throwIfAny();
    command_.positions.setZero(guard_.size());
    state_.resize(guard_.size());
  }

  /// Sets the first release time to now.
  void start() { nextRelease_ = clock_.now(); }

  /// Runs one period: waits for its release, reads, calls the policy, writes
  /// (or holds), then `afterWrite()` (e.g. a simulator's step), then the
  /// deadline accounting.
  template <class Policy, class AfterWrite>
  void runPeriod(Policy& policy, AfterWrite&& afterWrite) {
    const std::chrono::nanoseconds release = nextRelease_;
    clock_.sleepUntil(release);
    const std::chrono::nanoseconds begin = clock_.now();
    if (reset_.exchange(false, std::memory_order_acq_rel))
      guard_.reset(state_);
    else
      guard_.read(state_);
    bool produced = false;
    try {
      produced = policy(static_cast<const JointState&>(state_), command_);
      if (!produced) ++stats_.policyMisses;
    } catch (...) {
      ++stats_.policyExceptions;
      guard_.latchSafeHold(GuardFault::PolicyException);
      produced = false;
    }
    if (produced)
      guard_.write(command_);
    else
      guard_.hold();
    afterWrite();
    account(release, begin, clock_.now());
  }

  template <class Policy>
  void runPeriod(Policy& policy) {
    runPeriod(policy, [] {});
  }

  /// Runs `periods` periods (or until requestStop()).
  template <class Policy, class AfterWrite>
  void run(Policy& policy, std::uint64_t periods, AfterWrite&& afterWrite) {
    for (std::uint64_t k = 0; k < periods && !stop_.load(std::memory_order_acquire); ++k)
      runPeriod(policy, afterWrite);
  }

  /// Makes the next period start with the guard's reset() instead of read()
  /// (the operator's "resume"; the guard decides whether it clears); any thread.
  void requestReset() noexcept { reset_.store(true, std::memory_order_release); }

  /// Makes run() return after the current period; any thread.
  void requestStop() noexcept { stop_.store(true, std::memory_order_release); }

  [[nodiscard]] const LoopStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::chrono::nanoseconds nextRelease() const noexcept { return nextRelease_; }
  [[nodiscard]] const JointState& state() const noexcept { return state_; }
  [[nodiscard]] const JointCommand& command() const noexcept { return command_; }
  [[nodiscard]] const ControlLoopParams& params() const noexcept { return params_; }

 private:
  void account(std::chrono::nanoseconds release, std::chrono::nanoseconds begin,
               std::chrono::nanoseconds end) {
    const std::chrono::nanoseconds T = params_.period;
    const std::chrono::nanoseconds work = end - release;
    ++stats_.periods;
    stats_.maxStartDelay = std::max(stats_.maxStartDelay, begin - release);
    const auto missed =
        work.count() > 0 ? static_cast<std::uint64_t>((work.count() - 1) / T.count()) : 0;
    const auto bin =
        std::min<std::int64_t>(static_cast<std::int64_t>(LoopStats::histogramBins) - 1,
                               std::max<std::int64_t>(0, work.count() * 10 / T.count()));
    ++stats_.durationHistogram[static_cast<std::size_t>(bin)];
    if (work > T) {
      ++stats_.latePeriods;
      stats_.maxLateness = std::max(stats_.maxLateness, work - T);
      if (++stats_.overrunLevel >= params_.maxOverrunLevel &&
          guard_.mode() != GuardMode::SafeHold) {
        ++stats_.overrunLatches;
        guard_.latchSafeHold(GuardFault::Overrun);
      }
    } else {
      stats_.overrunLevel = std::max(0, stats_.overrunLevel - 1);
    }
    stats_.missedPeriods += missed;
    nextRelease_ = release + static_cast<std::int64_t>(missed + 1) * T;
  }

  Guard& guard_;
  Clock& clock_;
  ControlLoopParams params_;
  LoopStats stats_;
  std::chrono::nanoseconds nextRelease_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> reset_{false};
  JointState state_;
  JointCommand command_;
};

}  // namespace aegsbfn
