// aegsbfn/hardware/safety_guard.hpp - SafetyGuard<Hardware>, the layer
// between a controller (the actor's output u(t) used as joint targets) and a
// set of joints. It is itself a JointHardware, so a controller written for a
// plant runs unchanged through it (docs/hardware.md). No paper equation.
//
// Per control period the owner calls read() once, then write() with the
// policy's command, or hold() when the policy produced none. The guard
//  - rejects non-finite readings and commands and latches safe-hold;
//  - tolerates up to maxStaleReads - 1 failed or non-advancing reads in a row
//    (reusing the last good state; no new target is taken from stale data)
//    and latches on the maxStaleReads-th;
//  - repeats the last target for a period without a fresh command, holds the
//    last good measured position after staleHoldPeriods and latches after
//    staleLatchPeriods;
//  - latches when a measured joint speed stays above reflexVelocity for
//    reflexPeriods periods in a row;
//  - latches on an e-stop request (from any thread), on an invalid period,
//    after maxFailedWrites failed device writes in a row, or when its owner
//    asks (latchSafeHold(): loop overruns, a policy exception);
//  - passes every target through CommandLimiter (position limits shrunk by
//    positionMargin, velocity, acceleration);
//  - after activate() and after reset(), writes the measured position first,
//    rejects commands for startWindow seconds, then ramps to the policy's
//    targets at no more than rampVelocity.
// Safe-hold is latched: the guard brakes to the last good measured position
// and ignores the policy until reset() succeeds on a fresh, finite reading.
// Every intervention increments a named counter (SafetyCounters).
//
// Thread safety: one control thread calls everything except requestEStop(),
// which may be called from any thread at any time.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/hardware/command_limiter.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"

namespace aegsbfn {

/// Why safe-hold was latched (the first cause is kept until reset()).
enum class GuardFault : std::uint8_t {
  None,
  NonFiniteState,    ///< a reading held NaN or Inf
  NonFiniteCommand,  ///< a policy command held NaN or Inf
  InvalidCommand,    ///< a policy command of the wrong size
  StaleCommand,      ///< no fresh command for staleLatchPeriods periods
  StaleReads,        ///< maxStaleReads failed or non-advancing reads in a row
  Reflex,            ///< a joint faster than reflexVelocity for reflexPeriods periods
  EStop,             ///< requestEStop()
  InvalidPeriod,     ///< setPeriod() with T <= 0 or non-finite
  WriteFailures,     ///< maxFailedWrites failed device writes in a row
  Overrun,           ///< the control loop overran its period too often
  PolicyException,   ///< the policy threw
};

[[nodiscard]] constexpr std::string_view toString(GuardFault f) noexcept {
  switch (f) {
    case GuardFault::None:
      return "none";
    case GuardFault::NonFiniteState:
      return "non_finite_state";
    case GuardFault::NonFiniteCommand:
      return "non_finite_command";
    case GuardFault::InvalidCommand:
      return "invalid_command";
    case GuardFault::StaleCommand:
      return "stale_command";
    case GuardFault::StaleReads:
      return "stale_reads";
    case GuardFault::Reflex:
      return "reflex";
    case GuardFault::EStop:
      return "estop";
    case GuardFault::InvalidPeriod:
      return "invalid_period";
    case GuardFault::WriteFailures:
      return "write_failures";
    case GuardFault::Overrun:
      return "overrun";
    case GuardFault::PolicyException:
      return "policy_exception";
  }
  return "unknown";
}

/// What the guard is doing.
enum class GuardMode : std::uint8_t {
  Inactive,  ///< before activate() or after deactivate()
  Starting,  ///< holding the measured start position; commands rejected (start window)
  Ramping,   ///< moving to the policy's targets at <= rampVelocity
  Running,   ///< forwarding limited policy targets
  Holding,   ///< no fresh command for staleHoldPeriods: holding, not latched
  SafeHold,  ///< latched; only reset() leaves it
};

[[nodiscard]] constexpr std::string_view toString(GuardMode m) noexcept {
  switch (m) {
    case GuardMode::Inactive:
      return "inactive";
    case GuardMode::Starting:
      return "starting";
    case GuardMode::Ramping:
      return "ramping";
    case GuardMode::Running:
      return "running";
    case GuardMode::Holding:
      return "holding";
    case GuardMode::SafeHold:
      return "safe_hold";
  }
  return "unknown";
}

/// The guard's parameters. Vectors of limits have one entry per joint; a
/// scalar default applies to every joint whose vector is left empty.
struct SafetyGuardParams {
  Eigen::VectorXd lower;             ///< position limits (e.g. from the URDF), rad (n)
  Eigen::VectorXd upper;             ///< rad (n)
  double positionMargin = 0.0175;    ///< m: commands stay in [lower + m, upper - m], rad (1 deg)
  double maxVelocity = 2.0;          ///< |command velocity| limit, rad/s
  double maxAcceleration = 40.0;     ///< |command acceleration| limit, rad/s^2
  Eigen::VectorXd jointMaxVelocity;  ///< optional per-joint override, rad/s (0 or n)
  Eigen::VectorXd jointMaxAcceleration;  ///< optional per-joint override, rad/s^2 (0 or n)
  double period = 0.01;                  ///< T, s
  int staleHoldPeriods = 2;              ///< periods without a fresh command before holding
  int staleLatchPeriods = 10;            ///< periods without a fresh command before latching
  int maxStaleReads = 3;                 ///< failed/non-advancing reads in a row that latch
  double reflexVelocity = 6.0;  ///< measured |velocity| that counts as a reflex sample, rad/s
  int reflexPeriods = 3;        ///< reflex samples in a row that latch
  double startWindow = 0.25;    ///< s after activate()/reset() in which commands are rejected
  double rampVelocity = 0.5;    ///< |command velocity| while ramping to the policy, rad/s
  int maxFailedWrites = 3;      ///< failed device writes in a row that latch
};

/// One line per intervention kind; all start at zero. Counts are per joint
/// entry for the limits, per period or per event otherwise.
struct SafetyCounters {
  std::uint64_t periods = 0;             ///< read() calls while active
  std::uint64_t nonFiniteStates = 0;     ///< readings with NaN/Inf (each one)
  std::uint64_t nonFiniteCommands = 0;   ///< commands with NaN/Inf (each one)
  std::uint64_t invalidCommands = 0;     ///< commands of the wrong size
  std::uint64_t positionClamps = 0;      ///< target entries moved into the limits
  std::uint64_t velocityLimits = 0;      ///< entries shortened by the velocity limit
  std::uint64_t accelerationLimits = 0;  ///< entries changed by the acceleration bound
  std::uint64_t rampLimits = 0;          ///< entries slowed by the start ramp
  std::uint64_t staleCommands = 0;       ///< periods without a fresh command (hold() calls)
  std::uint64_t staleCommandHolds = 0;   ///< of those, periods spent holding
  std::uint64_t failedReads = 0;         ///< device reads that returned an error
  std::uint64_t staleReads = 0;          ///< failed or non-advancing reads (last state reused)
  std::uint64_t reflexTrips = 0;         ///< reflex latches
  std::uint64_t estops = 0;              ///< e-stops taken (a repeated request counts once)
  std::uint64_t startRejections = 0;     ///< commands rejected in the start window
  std::uint64_t heldCommands = 0;        ///< commands replaced by the hold (latched or stale read)
  std::uint64_t failedWrites = 0;        ///< device writes that returned an error
  std::uint64_t invalidPeriods = 0;      ///< setPeriod() calls with a bad T
  std::uint64_t externalLatches = 0;     ///< latchSafeHold() calls by the owner
  std::uint64_t safeHoldLatches = 0;     ///< entries into safe-hold
  std::uint64_t resets = 0;              ///< successful reset() calls

  /// Calls f(name, value) for every counter, in a fixed order (CSV columns).
  template <class F>
  void forEach(F&& f) const {
    f("periods", periods);
    f("non_finite_states", nonFiniteStates);
    f("non_finite_commands", nonFiniteCommands);
    f("invalid_commands", invalidCommands);
    f("position_clamps", positionClamps);
    f("velocity_limits", velocityLimits);
    f("acceleration_limits", accelerationLimits);
    f("ramp_limits", rampLimits);
    f("stale_commands", staleCommands);
    f("stale_command_holds", staleCommandHolds);
    f("failed_reads", failedReads);
    f("stale_reads", staleReads);
    f("reflex_trips", reflexTrips);
    f("estops", estops);
    f("start_rejections", startRejections);
    f("held_commands", heldCommands);
    f("failed_writes", failedWrites);
    f("invalid_periods", invalidPeriods);
    f("external_latches", externalLatches);
    f("safe_hold_latches", safeHoldLatches);
    f("resets", resets);
  }

  /// Interventions a nominal run should not see: every counter except
  /// periods, rampLimits, startRejections and resets.
  [[nodiscard]] std::uint64_t interventions() const noexcept {
    return nonFiniteStates + nonFiniteCommands + invalidCommands + positionClamps + velocityLimits +
           accelerationLimits + staleCommands + failedReads + staleReads + reflexTrips + estops +
           heldCommands + failedWrites + invalidPeriods + externalLatches + safeHoldLatches;
  }

  /// "periods,non_finite_states,..." (no newline).
  [[nodiscard]] static std::string csvHeader() {
    std::string s;
    SafetyCounters{}.forEach([&](std::string_view name, std::uint64_t) {
      if (!s.empty()) s += ',';
      s += name;
    });
    return s;
  }
  /// The values in csvHeader() order (no newline).
  [[nodiscard]] std::string csvRow() const {
    std::string s;
    forEach([&](std::string_view, std::uint64_t v) {
      if (!s.empty()) s += ',';
      s += std::to_string(v);
    });
    return s;
  }
};

/// One logged fault: what, which joint (or -1), in which period, the value.
struct FaultRecord {
  GuardFault fault = GuardFault::None;
  Index joint = -1;
  std::uint64_t period = 0;
  double value = 0.0;  ///< the offending reading/command/speed, or 0
};

/// The last FaultLog::capacity faults, oldest first; allocation-free.
class FaultLog {
 public:
  static constexpr std::size_t capacity = 64;

  void push(const FaultRecord& r) noexcept {
    records_[static_cast<std::size_t>(total_ % capacity)] = r;
    ++total_;
  }
  /// Faults logged since construction (may exceed capacity).
  [[nodiscard]] std::uint64_t total() const noexcept { return total_; }
  /// Records held (min(total, capacity)).
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::size_t>(std::min<std::uint64_t>(total_, capacity));
  }
  /// The k-th held record, 0 = oldest held.
  [[nodiscard]] const FaultRecord& operator[](std::size_t k) const noexcept {
    const std::uint64_t first = total_ > capacity ? total_ - capacity : 0;
    return records_[static_cast<std::size_t>((first + k) % capacity)];
  }

 private:
  std::array<FaultRecord, capacity> records_{};
  std::uint64_t total_ = 0;
};

template <JointHardware Hardware>
class SafetyGuard {
 public:
  using HardwareType = Hardware;

  /// @param hardware the guarded joints (moved in)
  /// @param params   limits and thresholds; lower/upper must have one entry per joint
  /// @throws std::invalid_argument listing every bad parameter
  SafetyGuard(Hardware hardware, SafetyGuardParams params)
      : hardware_(std::move(hardware)), params_(std::move(params)) {
    const auto n = static_cast<Index>(hardware_.jointNames().size());
    ProblemList problems("SafetyGuard");
    if (params_.lower.size() != n || params_.upper.size() != n)
      problems.add("expected ", n, " lower and upper limits, got ", params_.lower.size(), "/",
                   params_.upper.size());
    problems.requireNonNegative("positionMargin", params_.positionMargin);
    problems.requirePositive("maxVelocity", params_.maxVelocity);
    problems.requirePositive("maxAcceleration", params_.maxAcceleration);
    for (const auto* v : {&params_.jointMaxVelocity, &params_.jointMaxAcceleration})
      if (v->size() != 0 && v->size() != n)
        problems.add("expected 0 or ", n, " per-joint rate limits, got ", v->size());
    problems.requirePositive("period", params_.period);
    if (params_.staleHoldPeriods < 1)
      problems.add("staleHoldPeriods must be >= 1, got ", params_.staleHoldPeriods);
    if (params_.staleLatchPeriods < params_.staleHoldPeriods)
      problems.add("staleLatchPeriods must be >= staleHoldPeriods (", params_.staleHoldPeriods,
                   "), got ", params_.staleLatchPeriods);
    if (params_.maxStaleReads < 1)
      problems.add("maxStaleReads must be >= 1, got ", params_.maxStaleReads);
    problems.requirePositive("reflexVelocity", params_.reflexVelocity);
    if (params_.reflexPeriods < 1)
      problems.add("reflexPeriods must be >= 1, got ", params_.reflexPeriods);
    problems.requireNonNegative("startWindow", params_.startWindow);
    problems.requirePositive("rampVelocity", params_.rampVelocity);
    if (params_.maxFailedWrites < 1)
      problems.add("maxFailedWrites must be >= 1, got ", params_.maxFailedWrites);
    if (problems.empty())
      for (Index i = 0; i < n; ++i)
        if (!(params_.lower[i] + params_.positionMargin <=
              params_.upper[i] - params_.positionMargin))
          problems.add("joint ", i, " (", hardware_.jointNames()[static_cast<std::size_t>(i)],
                       "): limits [", params_.lower[i], ", ", params_.upper[i],
                       "] leave no room inside a margin of ", params_.positionMargin);
    problems.throwIfAny();

    const Eigen::VectorXd margin = Eigen::VectorXd::Constant(n, params_.positionMargin);
    limiter_ = CommandLimiter(params_.lower + margin, params_.upper - margin,
                              params_.jointMaxVelocity.size() == n
                                  ? params_.jointMaxVelocity
                                  : Eigen::VectorXd::Constant(n, params_.maxVelocity),
                              params_.jointMaxAcceleration.size() == n
                                  ? params_.jointMaxAcceleration
                                  : Eigen::VectorXd::Constant(n, params_.maxAcceleration));
    period_ = params_.period;
    startWindowPeriods_ =
        static_cast<std::uint64_t>(std::ceil(params_.startWindow / period_ - 1e-9));
    state_.resize(n);
    raw_.resize(n);
    output_.setZero(n);
    outputVelocity_.setZero(n);
    next_.setZero(n);
    target_.setZero(n);
    holdTarget_.setZero(n);
    brake_.setZero(n);
    command_.positions.setZero(n);
    reflexCount_.assign(static_cast<std::size_t>(n), 0);
  }

  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept {
    return hardware_.jointNames();
  }

  HardwareStatus configure() {
    if (HardwareStatus s = hardware_.configure(); !s) return s;
    return lifecycle_.configure();
  }

  /// Activates the joints; the guard starts in Starting (or stays latched).
  HardwareStatus activate() {
    if (HardwareStatus s = lifecycle_.activate(); !s) return s;
    if (HardwareStatus s = hardware_.activate(); !s) {
      lifecycle_.deactivate();
      return s;
    }
    if (mode_ != GuardMode::SafeHold) beginStart();
    return {};
  }

  HardwareStatus deactivate() {
    lifecycle_.deactivate();
    if (mode_ != GuardMode::SafeHold) mode_ = GuardMode::Inactive;
    return hardware_.deactivate();
  }

  /// Starts a control period: reads the joints and checks the reading.
  /// `out` receives the last good state (the new one when it is good).
  /// @return Ok, or the device's error for a failed read (out still holds the
  ///         last good state; the guard has counted it).
  HardwareStatus read(JointState& out) {
    if (HardwareStatus s = lifecycle_.requireConfigured("SafetyGuard: read()"); !s) return s;
    if (!lifecycle_.active()) {
      HardwareStatus s = hardware_.read(raw_);
      if (s) out = raw_;
      return s;
    }
    HardwareStatus s;
    switch (acquire(s)) {
      case Reading::NonFinite:
        latch(GuardFault::NonFiniteState, badJoint_, badValue_);
        break;
      case Reading::Stale:
        if (++consecutiveStale_ >= params_.maxStaleReads) latch(GuardFault::StaleReads, -1, 0.0);
        break;
      case Reading::Good:
        consecutiveStale_ = 0;
        state_ = raw_;
        if (!haveState_) takeStartPosition();
        checkReflex();
        break;
    }
    out = state_;
    return s;
  }

  /// Takes the policy's command for this period, limits it and writes it (or
  /// writes the hold command instead).
  /// @return Ok when the policy's (possibly limited) target was written; Held
  ///         when the hold command was written instead; a device error when
  ///         the write failed; NotActive outside activate()/deactivate().
  HardwareStatus write(const JointCommand& command) {
    if (HardwareStatus s = lifecycle_.requireActive("SafetyGuard: write()"); !s) return s;
    lastFreshPeriod_ = periodCount_;
    checkEStop();
    const Index n = size();
    if (command.positions.size() != n) {
      ++counters_.invalidCommands;
      latch(GuardFault::InvalidCommand, -1, static_cast<double>(command.positions.size()));
    } else {
      for (Index i = 0; i < n; ++i)
        if (!std::isfinite(command.positions[i])) {
          ++counters_.nonFiniteCommands;
          latch(GuardFault::NonFiniteCommand, i, command.positions[i]);
          break;
        }
    }
    switch (mode_) {
      case GuardMode::SafeHold:
        ++counters_.heldCommands;
        return emitHold(true);
      case GuardMode::Starting:
        if (periodCount_ < windowStart_ + startWindowPeriods_ || !haveState_) {
          ++counters_.startRejections;
          return emitHold(true);
        }
        mode_ = GuardMode::Ramping;
        break;
      case GuardMode::Holding:
        mode_ = GuardMode::Ramping;  // resume through the ramp
        break;
      default:
        break;
    }
    if (staleThisPeriod_) {  // no new target from stale data: keep the last one
      ++counters_.heldCommands;
      return emitTowards(target_, infinity(), true);
    }
    for (Index i = 0; i < n; ++i) target_[i] = command.positions[i];
    return emitTowards(target_, mode_ == GuardMode::Ramping ? params_.rampVelocity : infinity(),
                       false);
  }

  /// Ends a period in which the policy produced no command: repeats the last
  /// target, holds after staleHoldPeriods, latches after staleLatchPeriods.
  HardwareStatus hold() {
    if (HardwareStatus s = lifecycle_.requireActive("SafetyGuard: hold()"); !s) return s;
    checkEStop();
    ++counters_.staleCommands;
    if (mode_ == GuardMode::SafeHold) return emitHold(true);
    const std::uint64_t age = periodCount_ - lastFreshPeriod_;
    if (age >= static_cast<std::uint64_t>(params_.staleLatchPeriods)) {
      latch(GuardFault::StaleCommand, -1, static_cast<double>(age));
      return emitHold(true);
    }
    if (mode_ == GuardMode::Starting) return emitHold(true);
    if (age >= static_cast<std::uint64_t>(params_.staleHoldPeriods)) {
      if (mode_ != GuardMode::Holding) {
        mode_ = GuardMode::Holding;
        setHoldTarget();
      }
      ++counters_.staleCommandHolds;
      return emitHold(true);
    }
    return emitTowards(target_, mode_ == GuardMode::Ramping ? params_.rampVelocity : infinity(),
                       true);
  }

  /// Latches safe-hold from outside (loop overrun, policy exception).
  void latchSafeHold(GuardFault why) {
    ++counters_.externalLatches;
    latch(why, -1, 0.0);
  }

  /// Requests an e-stop; safe to call from any thread, idempotent. The next
  /// write() or hold() writes the hold command; only reset() clears it.
  void requestEStop() noexcept { estopRequested_.store(true, std::memory_order_release); }

  /// Leaves safe-hold when a fresh (advancing), finite reading is available;
  /// the guard then starts again (start window, ramp). Call it instead of
  /// read() at the start of a period: it is that period's read, and a bad
  /// reading is counted like one (the guard stays latched).
  /// @param out receives the last good state, as read() does
  /// @return Ok, or why the guard stays latched.
  HardwareStatus reset(JointState& out) {
    if (HardwareStatus s = lifecycle_.requireActive("SafetyGuard: reset()"); !s) return s;
    HardwareStatus s;
    const Reading r = acquire(s);
    out = state_;
    if (r == Reading::NonFinite) {
      log_.push({GuardFault::NonFiniteState, badJoint_, periodCount_, badValue_});
      return HardwareStatus::failure(
          HardwareStatusCode::Held,
          concat("SafetyGuard: reset() refused, reading of joint ", badJoint_, " is ", badValue_),
          badJoint_);
    }
    if (r == Reading::Stale)
      return s ? HardwareStatus::failure(HardwareStatusCode::Held,
                                         "SafetyGuard: reset() refused, the reading is not fresh")
               : s;
    if (badPeriod_)
      return HardwareStatus::failure(HardwareStatusCode::InvalidPeriod,
                                     "SafetyGuard: reset() refused, set a valid period first");
    estopRequested_.store(false, std::memory_order_release);
    estopTaken_ = false;
    latched_ = GuardFault::None;
    state_ = raw_;
    beginStart();
    takeStartPosition();
    ++counters_.resets;
    out = state_;
    return {};
  }

  /// Sets the control period T used by the limiter. A T <= 0 or non-finite T
  /// is refused (InvalidPeriod), counted and latches safe-hold; the held
  /// command is then the last output, unchanged (no division by T).
  HardwareStatus setPeriod(double period) {
    if (!(period > 0.0 && std::isfinite(period))) {
      ++counters_.invalidPeriods;
      latch(GuardFault::InvalidPeriod, -1, period);
      badPeriod_ = true;
      return {HardwareStatusCode::InvalidPeriod, -1, {}};
    }
    period_ = period;
    badPeriod_ = false;
    return {};
  }

  [[nodiscard]] GuardMode mode() const noexcept { return mode_; }
  /// The first fault of the current latch (None when not latched).
  [[nodiscard]] GuardFault latchedFault() const noexcept { return latched_; }
  [[nodiscard]] const SafetyCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const FaultLog& faultLog() const noexcept { return log_; }
  /// Periods since construction (read() calls while active).
  [[nodiscard]] std::uint64_t period() const noexcept { return periodCount_; }
  /// The targets last written to the joints, rad.
  [[nodiscard]] const Eigen::VectorXd& lastOutput() const noexcept { return output_; }
  [[nodiscard]] const SafetyGuardParams& params() const noexcept { return params_; }
  [[nodiscard]] const CommandLimiter& limiter() const noexcept { return limiter_; }
  [[nodiscard]] Hardware& hardware() noexcept { return hardware_; }
  [[nodiscard]] const Hardware& hardware() const noexcept { return hardware_; }
  [[nodiscard]] Index size() const noexcept { return limiter_.size(); }

 private:
  static constexpr double infinity() noexcept { return std::numeric_limits<double>::infinity(); }

  static std::pair<Index, double> firstNonFinite(const JointState& s) noexcept {
    for (const Eigen::VectorXd* v : {&s.positions, &s.velocities, &s.efforts})
      for (Index i = 0; i < v->size(); ++i)
        if (!std::isfinite((*v)[i])) return {i, (*v)[i]};
    return {-1, 0.0};
  }

  enum class Reading { Good, NonFinite, Stale };

  // Reads the device into raw_ and classifies (and counts) the reading. A
  // period starts here.
  Reading acquire(HardwareStatus& s) {
    ++periodCount_;
    ++counters_.periods;
    staleThisPeriod_ = true;
    s = hardware_.read(raw_);
    const Index n = size();
    if (s && (raw_.positions.size() != n || raw_.velocities.size() != n))
      s = {HardwareStatusCode::SizeMismatch, -1, {}};
    if (!s) {
      ++counters_.failedReads;
      ++counters_.staleReads;
      return Reading::Stale;
    }
    const auto [joint, value] = firstNonFinite(raw_);
    if (joint >= 0 || !std::isfinite(raw_.timestamp)) {
      ++counters_.nonFiniteStates;
      badJoint_ = joint;
      badValue_ = joint >= 0 ? value : raw_.timestamp;
      return Reading::NonFinite;
    }
    if (haveState_ && !(raw_.timestamp > state_.timestamp)) {
      ++counters_.staleReads;
      return Reading::Stale;
    }
    staleThisPeriod_ = false;
    return Reading::Good;
  }

  void beginStart() {
    mode_ = GuardMode::Starting;
    haveState_ = false;
    consecutiveStale_ = 0;
    consecutiveFailedWrites_ = 0;
    std::fill(reflexCount_.begin(), reflexCount_.end(), 0);
    lastFreshPeriod_ = periodCount_;
  }

  // The first good reading after a start: the output starts there (bumpless).
  void takeStartPosition() {
    haveState_ = true;
    windowStart_ = periodCount_;
    for (Index i = 0; i < size(); ++i) output_[i] = limiter_.clampPosition(i, state_.positions[i]);
    outputVelocity_.setZero();
    target_ = output_;
    holdTarget_ = output_;
  }

  void setHoldTarget() {
    if (!haveState_) {
      holdTarget_ = output_;
      return;
    }
    for (Index i = 0; i < size(); ++i)
      holdTarget_[i] = limiter_.clampPosition(i, state_.positions[i]);
  }

  void checkReflex() {
    for (Index i = 0; i < size(); ++i) {
      auto& c = reflexCount_[static_cast<std::size_t>(i)];
      if (std::abs(state_.velocities[i]) > params_.reflexVelocity) {
        if (++c >= params_.reflexPeriods) {
          ++counters_.reflexTrips;
          latch(GuardFault::Reflex, i, state_.velocities[i]);
          std::fill(reflexCount_.begin(), reflexCount_.end(), 0);
          return;
        }
      } else {
        c = 0;
      }
    }
  }

  void checkEStop() {
    if (!estopTaken_ && estopRequested_.load(std::memory_order_acquire)) {
      estopTaken_ = true;
      ++counters_.estops;
      latch(GuardFault::EStop, -1, 0.0);
    }
  }

  void latch(GuardFault why, Index joint, double value) {
    log_.push({why, joint, periodCount_, value});
    if (mode_ == GuardMode::SafeHold) return;
    mode_ = GuardMode::SafeHold;
    latched_ = why;
    ++counters_.safeHoldLatches;
    setHoldTarget();
  }

  // Brakes towards holdTarget_ within the rate limits.
  HardwareStatus emitHold(bool held) {
    const Index n = size();
    for (Index i = 0; i < n; ++i) {
      const double e = holdTarget_[i] - output_[i];
      const double a = limiter_.maxAcceleration()[i];
      const double speed = std::min(std::abs(e) / period_, std::sqrt(2.0 * a * std::abs(e)));
      brake_[i] = output_[i] + std::copysign(speed, e) * period_;
      if (std::abs(e) / period_ <= speed) brake_[i] = holdTarget_[i];
    }
    return emitTowards(brake_, infinity(), held);
  }

  HardwareStatus emitTowards(const Eigen::VectorXd& target, double cap, bool held) {
    // Nothing is written before the first good reading: there is no safe
    // position to command yet.
    if (!haveState_) return {HardwareStatusCode::Held, -1, {}};
    LimitCounts counts;
    HardwareStatus s;
    if (badPeriod_) {
      next_ = output_;  // T is not usable: hold the last output as it is
    } else {
      s = limiter_.limit(target, output_, outputVelocity_, period_, cap, next_, counts);
      if (!s) next_ = output_;
    }
    counters_.positionClamps += counts.position;
    if (cap < infinity()) {  // the start ramp: expected, counted apart
      counters_.rampLimits += counts.velocity + counts.acceleration;
    } else {
      counters_.velocityLimits += counts.velocity;
      counters_.accelerationLimits += counts.acceleration;
    }
    if (mode_ == GuardMode::Ramping && !held && counts.velocity + counts.acceleration == 0)
      mode_ = GuardMode::Running;  // caught up (a target clamped to a limit counts as reached)
    command_.positions = next_;
    HardwareStatus w = hardware_.write(command_);
    if (!w) {
      ++counters_.failedWrites;
      if (++consecutiveFailedWrites_ >= params_.maxFailedWrites)
        latch(GuardFault::WriteFailures, w.joint, 0.0);
      return w;
    }
    consecutiveFailedWrites_ = 0;
    if (!badPeriod_)
      for (Index i = 0; i < size(); ++i) outputVelocity_[i] = (next_[i] - output_[i]) / period_;
    output_ = next_;
    if (held) return {HardwareStatusCode::Held, -1, {}};
    return {};
  }

  Hardware hardware_;
  SafetyGuardParams params_;
  CommandLimiter limiter_;
  JointLifecycle lifecycle_{"SafetyGuard"};
  double period_ = 0.01;
  bool badPeriod_ = false;
  std::uint64_t startWindowPeriods_ = 0;

  GuardMode mode_ = GuardMode::Inactive;
  GuardFault latched_ = GuardFault::None;
  SafetyCounters counters_;
  FaultLog log_;
  std::atomic<bool> estopRequested_{false};
  bool estopTaken_ = false;

  std::uint64_t periodCount_ = 0;
  std::uint64_t lastFreshPeriod_ = 0;
  std::uint64_t windowStart_ = 0;
  int consecutiveStale_ = 0;
  Index badJoint_ = -1;
  double badValue_ = 0.0;
  int consecutiveFailedWrites_ = 0;
  bool haveState_ = false;
  bool staleThisPeriod_ = false;
  std::vector<int> reflexCount_;

  JointState state_, raw_;
  Eigen::VectorXd output_, outputVelocity_, next_, target_, holdTarget_, brake_;
  JointCommand command_;
};

static_assert(JointHardware<SafetyGuard<LoopbackJoints>>, "SafetyGuard must satisfy JointHardware");

}  // namespace aegsbfn
