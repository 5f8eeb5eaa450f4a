// aegsbfn/hardware/command_limiter.hpp - CommandLimiter, the position and
// rate limits applied to every joint command on its way to the device
// (docs/hardware.md, "Limits"). No paper equation: it sits between the
// actor's output u(t) and the joints.
//
// For each joint i and control period T, with q the previous output and v its
// velocity (q - q_before) / T, a target p becomes
//
//   p' = clamp(p, lower_i, upper_i)                                  (position)
//   w  = (p' - q) / T, kept inside [v - a_i T, v + a_i T]            (acceleration)
//                      and [-v_i, v_i]                               (velocity)
//                      and the braking bound: after this period the joint
//                      can still stop before the limit ahead, braking by
//                      a_i T per period                              (no overshoot)
//   output = q + w T, clamped to [lower_i, upper_i] once more.
//
// The braking bound keeps the next period feasible: if w was allowed, w - a_i T
// is allowed next time, so the limits never contradict each other (up to
// rounding, which the final clamp absorbs).
//
// A target that breaks no limit is returned bit-identical (the output is p
// itself, not q + w T). Rejecting non-finite targets is the caller's job
// (SafetyGuard does it before calling); a non-finite or non-positive T is an
// error returned as a value, and no division happens.
//
// Thread safety: a const object may be shared; limit() writes only its
// output arguments.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"

namespace aegsbfn {

/// How many joint entries each limit changed in one limit() call.
struct LimitCounts {
  std::uint64_t position = 0;      ///< targets moved into [lower, upper]
  std::uint64_t velocity = 0;      ///< steps shortened by the velocity limit (or a cap)
  std::uint64_t acceleration = 0;  ///< steps changed by the acceleration or braking bound
};

class CommandLimiter {
 public:
  CommandLimiter() = default;

  /// @param lower,upper position limits with any margin already applied, rad (n each)
  /// @param maxVelocity    |velocity| limit per joint, rad/s (finite, > 0)
  /// @param maxAcceleration |acceleration| limit per joint, rad/s^2 (finite, > 0)
  CommandLimiter(Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd maxVelocity,
                 Eigen::VectorXd maxAcceleration)
      : lower_(std::move(lower)),
        upper_(std::move(upper)),
        maxVelocity_(std::move(maxVelocity)),
        maxAcceleration_(std::move(maxAcceleration)) {
    ProblemList problems("CommandLimiter");
    const Index n = lower_.size();
    if (n == 0) problems.add("expected at least one joint");
    if (upper_.size() != n || maxVelocity_.size() != n || maxAcceleration_.size() != n)
      problems.add("expected ", n, " entries in every limit vector, got upper ", upper_.size(),
                   ", velocity ", maxVelocity_.size(), ", acceleration ", maxAcceleration_.size());
    else
      for (Index i = 0; i < n; ++i) {
        if (!(std::isfinite(lower_[i]) && std::isfinite(upper_[i]) && lower_[i] <= upper_[i]))
          problems.add("joint ", i, ": expected finite limits with lower <= upper, got [",
                       lower_[i], ", ", upper_[i], "]");
        problems.requirePositive(concat("joint ", i, " velocity limit"), maxVelocity_[i]);
        problems.requirePositive(concat("joint ", i, " acceleration limit"), maxAcceleration_[i]);
      }
    problems.throwIfAny();
  }

  [[nodiscard]] Index size() const noexcept { return lower_.size(); }
  [[nodiscard]] const Eigen::VectorXd& lower() const noexcept { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upper() const noexcept { return upper_; }
  [[nodiscard]] const Eigen::VectorXd& maxVelocity() const noexcept { return maxVelocity_; }
  [[nodiscard]] const Eigen::VectorXd& maxAcceleration() const noexcept { return maxAcceleration_; }

  /// The target clamped into the position limits (bit-identical when inside).
  [[nodiscard]] double clampPosition(Index i, double target) const noexcept {
    if (target < lower_[i]) return lower_[i];
    if (target > upper_[i]) return upper_[i];
    return target;
  }

  /// Limits one period's targets (see the file comment). Allocation-free when
  /// `out` already has n entries.
  /// @param target     finite targets, rad (n)
  /// @param previous   the previous output q, rad (n)
  /// @param velocity   the previous output's velocity v, rad/s (n)
  /// @param period     T, s (finite, > 0; else InvalidPeriod and `out` untouched)
  /// @param velocityCap an extra |velocity| cap for every joint, rad/s (e.g. a
  ///                    start ramp; +inf for none)
  /// @param out        the limited targets, rad (n)
  /// @param counts     incremented per changed entry
  HardwareStatus limit(const Eigen::VectorXd& target, const Eigen::VectorXd& previous,
                       const Eigen::VectorXd& velocity, double period, double velocityCap,
                       Eigen::VectorXd& out, LimitCounts& counts) const {
    if (!(period > 0.0 && std::isfinite(period)))
      return {HardwareStatusCode::InvalidPeriod, -1, {}};
    const Index n = size();
    if (target.size() != n || previous.size() != n || velocity.size() != n)
      return {HardwareStatusCode::SizeMismatch, -1, {}};
    out.resize(n);
    for (Index i = 0; i < n; ++i) {
      const double p = clampPosition(i, target[i]);
      if (p != target[i]) ++counts.position;
      const double q = previous[i], v = velocity[i], a = maxAcceleration_[i];
      const double vmax = std::min(maxVelocity_[i], velocityCap);
      const double accLo = v - a * period, accHi = v + a * period;
      const double w = (p - q) / period;
      if (w >= accLo && w <= accHi && std::abs(w) <= vmax &&
          canStop(std::abs(w), w > 0.0 ? upper_[i] - q : q - lower_[i], a, period)) {
        out[i] = p;
        continue;
      }
      double lo = std::max(-vmax, -brakingSpeed(q - lower_[i], a, period));
      double hi = std::min(vmax, brakingSpeed(upper_[i] - q, a, period));
      // Acceleration first: when the velocity window and the acceleration
      // window do not meet (a cap lowered below the current speed), slow
      // down as fast as allowed.
      lo = std::clamp(lo, accLo, accHi);
      hi = std::clamp(hi, accLo, accHi);
      const double bounded = std::clamp(w, lo, hi);
      if (std::abs(bounded) == vmax)
        ++counts.velocity;
      else
        ++counts.acceleration;
      out[i] = clampPosition(i, q + bounded * period);
    }
    return {};
  }

 private:
  // Distance covered by moving one period at speed w and then braking by
  // a T per period until stopped: T (w + sum_{k>=1} max(0, w - k a T)).
  static double stoppingDistance(double w, double a, double period) noexcept {
    const double m = std::floor(w / (a * period));
    return period * (w + m * w - a * period * m * (m + 1.0) / 2.0);
  }
  static bool canStop(double w, double distance, double a, double period) noexcept {
    return stoppingDistance(w, a, period) <= std::max(0.0, distance) + 1e-12;
  }
  // The largest w with stoppingDistance(w) <= distance (the inverse of the
  // piecewise-linear stoppingDistance).
  static double brakingSpeed(double distance, double a, double period) noexcept {
    const double unit = a * period * period;
    const double D = std::max(0.0, distance) / unit;
    double m = std::floor((std::sqrt(8.0 * D + 1.0) - 1.0) / 2.0);
    while ((m + 1.0) * (m + 2.0) / 2.0 <= D) m += 1.0;
    while (m > 0.0 && m * (m + 1.0) / 2.0 > D) m -= 1.0;
    const double x = (D + m * (m + 1.0) / 2.0) / (m + 1.0);
    return x * a * period;
  }

  Eigen::VectorXd lower_, upper_, maxVelocity_, maxAcceleration_;
};

}  // namespace aegsbfn
