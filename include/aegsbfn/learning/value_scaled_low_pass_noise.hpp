// aegsbfn/learning/value_scaled_low_pass_noise.hpp - low-pass-filtered
// Gaussian noise (aegsbfn::LowPassNoise) whose output is optionally scaled
// down where the critic's value is high (the idea of
// aegsbfn::ValueScaledNoise, Doya 2000), so that a robot that has got up is
// not pushed over by its own exploration, and optionally by a per-trial
// factor set between trials (setTrialScale; SuccessSettling sets it from the
// recent success rate, success_settling.hpp).
//
//   n(t) = LowPass(t) * k(V(s(t))) * m,
//   k(V) = max(minScale, min(1, (v1 - V) / (v1 - v0)))   if v1 > v0,
//   k(V) = 1                                              otherwise (default),
//   m    = the trial scale, in [0, 1] (default 1).
//
// The filter runs unscaled (its state is LowPassNoise's), so with both
// scalings off the draws and outputs are LowPassNoise's bit for bit (a
// factor of exactly 1 is not applied), and so is the checkpoint record
// (NoiseCodec in aegsbfn/io/noise_serializer.hpp: id "low-pass", the same
// parameters; the value scaling adds noise.v0, noise.v1 and noise.min_scale).
// The trial scale is not part of the state: whoever sets it (a schedule)
// keeps what it needs to set it again after a resume.
// The same n(t) is what eq. 4 correlates with the TD error, so scaling it
// down slows the actor's learning by the same factor.
//
// Thread safety: one policy per agent; not shared.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn {

class ValueScaledLowPassNoise {
 public:
  struct Params {
    LowPassNoise::Params lowPass;  ///< the filter: sigma, tau
    double v0 = 0.0;               ///< full noise at or below this value
    double v1 = 0.0;               ///< noise scaled to minScale at or above (v1 > v0 turns it on)
    double minScale = 0.0;         ///< the smallest scale, in [0, 1]
  };
  using State = LowPassNoise::State;

  /// @param p validated here; throws std::invalid_argument listing every problem.
  /// @param dt the learner's control period, s (> 0; core/policy_params.hpp).
  ValueScaledLowPassNoise(Params p, double dt)
      : params_(checked(p, dt)), lowPass_(params_.lowPass, dt) {}

  /// True when v1 > v0 (the value scaling is on).
  [[nodiscard]] bool scaled() const noexcept { return params_.v1 > params_.v0; }

  /// k(V), see the file comment (a NaN value gives 1).
  [[nodiscard]] double scale(double value) const noexcept {
    if (!scaled()) return 1.0;
    const double x = (params_.v1 - value) / (params_.v1 - params_.v0);
    if (std::isnan(x)) return 1.0;
    return std::max(params_.minScale, std::min(1.0, x));
  }

  /// Sets the trial scale m (see the file comment), applied from the next
  /// sample() on; call it between trials.
  /// @param m in [0, 1]; throws std::invalid_argument otherwise (nothing changes).
  void setTrialScale(double m) {
    if (!(m >= 0.0 && m <= 1.0))
      throwInvalidArgument("ValueScaledLowPassNoise::setTrialScale", "m must be in [0, 1], got ",
                           m);
    trialScale_ = m;
  }
  [[nodiscard]] double trialScale() const noexcept { return trialScale_; }

  void beginTrial(Index actionDim) { lowPass_.beginTrial(actionDim); }

  template <class Derived>
  void sample(RandomStream& rng, double value, Eigen::MatrixBase<Derived>& out) {
    lowPass_.sample(rng, value, out);
    if (scaled()) out *= typename Derived::Scalar(scale(value));
    if (trialScale_ != 1.0) out *= typename Derived::Scalar(trialScale_);
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] const LowPassNoise& lowPass() const noexcept { return lowPass_; }
  /// The control period, s (the learner's).
  [[nodiscard]] double dt() const noexcept { return lowPass_.dt(); }
  [[nodiscard]] const State& state() const noexcept { return lowPass_.state(); }
  void restore(const State& s) { lowPass_.restore(s); }

 private:
  static Params checked(const Params& p, double dt) {
    ProblemList problems("ValueScaledLowPassNoise::Params");
    LowPassNoise::validate(p.lowPass, dt, problems);
    problems.requireFinite("v0", p.v0);
    problems.requireFinite("v1", p.v1);
    if (!(p.minScale >= 0.0 && p.minScale <= 1.0))
      problems.add("min_scale must be in [0, 1], got ", p.minScale);
    problems.throwIfAny();
    return p;
  }

  Params params_;
  LowPassNoise lowPass_;
  double trialScale_ = 1.0;
};

static_assert(NoisePolicy<ValueScaledLowPassNoise, Vector<double, 3>>);

}  // namespace aegsbfn
