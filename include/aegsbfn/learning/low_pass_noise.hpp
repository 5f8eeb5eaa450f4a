// aegsbfn/learning/low_pass_noise.hpp - low-pass-filtered Gaussian
// exploration noise (as Morimoto & Doya use for their stand-up learner):
// white noise through a first-order filter with time constant tau, so that
// successive n(t) are correlated over about tau seconds and the robot
// explores with smooth, sustained pushes instead of 100 Hz jitter.
//
// Per action dimension j, with a = exp(-dt/tau) and w ~ N(0, 1):
//   n_j(t) = a * n_j(t - dt) + sigma * sqrt(1 - a^2) * w_j(t)
// which is the exact discretization of an Ornstein-Uhlenbeck process whose
// stationary standard deviation is sigma. The filter starts at 0 in each
// trial (beginTrial); its value is the policy's only state (state()).
// dt is the learner's control period, handed to the policy when the learner
// builds it (core/policy_params.hpp).
//
// Thread safety: one policy per agent; not shared.
#pragma once

#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn {

class LowPassNoise {
 public:
  struct Params {
    double sigma = 0.5;  ///< stationary standard deviation (pre-squash units)
    double tau = 0.1;    ///< filter time constant, s (> 0)
  };

  /// The filter value n(t - dt), one entry per action dimension (trial-local:
  /// reset to zero by beginTrial).
  struct State {
    VectorX<double> filter;
    friend bool operator==(const State& a, const State& b) {
      return a.filter.size() == b.filter.size() && a.filter == b.filter;
    }
  };

  /// @param params validated here; throws std::invalid_argument listing every problem.
  /// @param dt the learner's control period, s (> 0).
  LowPassNoise(Params params, double dt) : params_(params), dt_(dt) {
    ProblemList problems("LowPassNoise::Params");
    validate(params_, dt_, problems);
    problems.throwIfAny();
    decay_ = std::exp(-dt_ / params_.tau);
    drive_ = params_.sigma * std::sqrt(1.0 - decay_ * decay_);
  }

  static void validate(const Params& p, double dt, ProblemList& problems) {
    problems.requireNonNegative("sigma", p.sigma);
    problems.requirePositive("tau", p.tau);
    problems.requirePositive("dt", dt);
  }

  /// Zeroes the filter (allocates only when the action dimension changes).
  void beginTrial(Index actionDim) { state_.filter.setZero(actionDim); }

  /// @param rng the agent's stream; one normal() per action dimension.
  /// @param value V(s(t)) (not used).
  /// @param out n(t); must have as many entries as given to beginTrial.
  template <class Derived>
  void sample(RandomStream& rng, double /*value*/, Eigen::MatrixBase<Derived>& out) {
    using Scalar = typename Derived::Scalar;
    AEGSBFN_ASSERT(out.size() == state_.filter.size(), "LowPassNoise: beginTrial not called");
    for (Index j = 0; j < out.size(); ++j) {
      state_.filter(j) = decay_ * state_.filter(j) + drive_ * rng.normal();
      out(j) = Scalar(state_.filter(j));
    }
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  /// The control period, s (the learner's).
  [[nodiscard]] double dt() const noexcept { return dt_; }
  /// exp(-dt/tau), the filter's per-step decay.
  [[nodiscard]] double decay() const noexcept { return decay_; }
  [[nodiscard]] const State& state() const noexcept { return state_; }
  /// Throws std::invalid_argument on a non-finite filter value.
  void restore(const State& s) {
    if (!s.filter.allFinite())
      throwInvalidArgument("LowPassNoise::restore", "filter has a NaN or Inf entry");
    state_ = s;
  }

 private:
  Params params_;
  double dt_;
  State state_;
  double decay_ = 0.0;
  double drive_ = 0.0;
};

static_assert(NoisePolicy<LowPassNoise, Vector<double, 3>>);

}  // namespace aegsbfn
