// aegsbfn/learning/value_scaled_noise.hpp - Gaussian exploration noise whose
// size shrinks as the value grows (Doya 2000, "Reinforcement learning in
// continuous time and space"): explore much where the critic expects little,
// little where it expects much.
//
//   sigma(t) = sigma0 * min(1, max(0, (V1 - V(s(t))) / (V1 - V0)))
//   n_j(t) ~ N(0, sigma(t)^2), independent across j and t
//
// so sigma = sigma0 at or below V0, falls linearly, and is 0 at or above V1.
// A normal deviate is drawn per dimension even when sigma(t) = 0, so the
// agent's stream advances identically whatever the value is.
//
// Thread safety: immutable after construction; draws use the caller's stream.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn {

class ValueScaledNoise {
 public:
  /// Set v0 and v1 to the range the task's values live in; the defaults suit
  /// values of order one.
  struct Params {
    double sigma0 = 0.5;  ///< largest standard deviation (pre-squash units)
    double v0 = -1.0;     ///< V0: at or below this value, sigma = sigma0
    double v1 = 1.0;      ///< V1 (> V0): at or above this value, sigma = 0
  };

  /// No mutable state between draws.
  struct State {
    friend bool operator==(const State&, const State&) = default;
  };

  ValueScaledNoise() : ValueScaledNoise(Params{}) {}
  explicit ValueScaledNoise(Params params) : params_(params) {
    ProblemList problems("ValueScaledNoise::Params");
    validate(params_, problems);
    problems.throwIfAny();
  }

  static void validate(const Params& p, ProblemList& problems) {
    problems.requireNonNegative("sigma0", p.sigma0);
    problems.requireFinite("v0", p.v0);
    problems.requireFinite("v1", p.v1);
    if (std::isfinite(p.v0) && std::isfinite(p.v1) && !(p.v1 > p.v0))
      problems.add("v1 must be > v0, got v0 = ", p.v0, " and v1 = ", p.v1);
  }

  /// sigma(t) for the value V(s(t)) (a NaN value gives sigma0).
  [[nodiscard]] double sigma(double value) const noexcept {
    const double x = (params_.v1 - value) / (params_.v1 - params_.v0);
    if (std::isnan(x)) return params_.sigma0;
    return params_.sigma0 * std::min(1.0, std::max(0.0, x));
  }

  void beginTrial(Index /*actionDim*/) noexcept {}

  /// @param rng the agent's stream; one normal() per action dimension.
  /// @param value V(s(t)), the critic's value at the current state.
  /// @param out n(t).
  template <class Derived>
  void sample(RandomStream& rng, double value, Eigen::MatrixBase<Derived>& out) const {
    using Scalar = typename Derived::Scalar;
    const double s = sigma(value);
    for (Index j = 0; j < out.size(); ++j) out(j) = Scalar(s * rng.normal());
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] State state() const noexcept { return {}; }
  void restore(const State& /*state*/) noexcept {}

 private:
  Params params_;
};

static_assert(NoisePolicy<ValueScaledNoise, Vector<double, 3>>);

}  // namespace aegsbfn
