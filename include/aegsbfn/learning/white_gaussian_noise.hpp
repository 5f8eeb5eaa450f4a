// aegsbfn/learning/white_gaussian_noise.hpp - white Gaussian exploration
// noise with a fixed standard deviation: n_j(t) ~ N(0, sigma^2), independent
// across action dimensions and steps (paper eq. 1; the chapter leaves n(t)
// unspecified, this is the simplest reading).
//
// Thread safety: immutable after construction; draws use the caller's stream.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn {

class WhiteGaussianNoise {
 public:
  struct Params {
    /// Standard deviation of n_j, in units of the actor's pre-squash output
    /// (g'(0) = 1/2, so sigma = 0.5 moves u by about u_max/4 near u = 0).
    double sigma = 0.5;
  };

  /// No mutable state between draws.
  struct State {
    friend bool operator==(const State&, const State&) = default;
  };

  WhiteGaussianNoise() : WhiteGaussianNoise(Params{}) {}
  explicit WhiteGaussianNoise(Params params) : params_(params) {
    ProblemList problems("WhiteGaussianNoise::Params");
    validate(params_, problems);
    problems.throwIfAny();
  }

  static void validate(const Params& p, ProblemList& problems) {
    problems.requireNonNegative("sigma", p.sigma);
  }

  void beginTrial(Index /*actionDim*/) noexcept {}

  /// @param rng the agent's stream; one normal() per action dimension.
  /// @param value V(s(t)) (not used).
  /// @param out n(t).
  template <class Derived>
  void sample(RandomStream& rng, double /*value*/, Eigen::MatrixBase<Derived>& out) const {
    using Scalar = typename Derived::Scalar;
    for (Index j = 0; j < out.size(); ++j) out(j) = Scalar(params_.sigma * rng.normal());
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] State state() const noexcept { return {}; }
  void restore(const State& /*state*/) noexcept {}

 private:
  Params params_;
};

static_assert(NoisePolicy<WhiteGaussianNoise, Vector<double, 3>>);

}  // namespace aegsbfn
