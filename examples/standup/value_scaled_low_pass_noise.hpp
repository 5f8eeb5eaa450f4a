// examples/standup/value_scaled_low_pass_noise.hpp - the stand-up program's
// exploration noise: low-pass-filtered Gaussian noise (aegsbfn::LowPassNoise)
// whose output is optionally scaled down where the critic's value is high
// (the idea of aegsbfn::ValueScaledNoise, Doya 2000), so that a robot that
// has got up is not pushed over by its own exploration.
//
//   n(t) = LowPass(t) * k(V(s(t))),
//   k(V) = max(minScale, min(1, (v1 - V) / (v1 - v0)))   if v1 > v0,
//   k(V) = 1                                              otherwise (default).
//
// The filter runs unscaled (its state is LowPassNoise's), so with the
// scaling off the draws and outputs are LowPassNoise's bit for bit, and so is
// the checkpoint record (NoiseCodec below: id "low-pass", the same
// parameters; the scaling adds noise.v0, noise.v1 and noise.min_scale).
//
// Thread safety: one policy per agent; not shared.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/io/noise_serializer.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn::examples {

class ValueScaledLowPassNoise {
 public:
  struct Params {
    double sigma = 0.5;     ///< LowPassNoise: stationary sd, pre-squash units
    double tau = 0.1;       ///< LowPassNoise: filter time constant, s
    double dt = 0.01;       ///< control period, s
    double v0 = 0.0;        ///< full noise at or below this value
    double v1 = 0.0;        ///< noise scaled to minScale at or above (v1 > v0 turns it on)
    double minScale = 0.0;  ///< the smallest scale, in [0, 1]
  };
  using State = LowPassNoise::State;

  ValueScaledLowPassNoise() : ValueScaledLowPassNoise(Params{}) {}
  explicit ValueScaledLowPassNoise(Params p) : params_(checked(p)), lowPass_(lowPassParams(p)) {}

  /// True when v1 > v0 (the value scaling is on).
  [[nodiscard]] bool scaled() const noexcept { return params_.v1 > params_.v0; }

  /// k(V), see the file comment (a NaN value gives 1).
  [[nodiscard]] double scale(double value) const noexcept {
    if (!scaled()) return 1.0;
    const double x = (params_.v1 - value) / (params_.v1 - params_.v0);
    if (std::isnan(x)) return 1.0;
    return std::max(params_.minScale, std::min(1.0, x));
  }

  void beginTrial(Index actionDim) { lowPass_.beginTrial(actionDim); }

  template <class Derived>
  void sample(RandomStream& rng, double value, Eigen::MatrixBase<Derived>& out) {
    lowPass_.sample(rng, value, out);
    if (scaled()) out *= typename Derived::Scalar(scale(value));
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] const LowPassNoise& lowPass() const noexcept { return lowPass_; }
  [[nodiscard]] const State& state() const noexcept { return lowPass_.state(); }
  void restore(const State& s) { lowPass_.restore(s); }

 private:
  static LowPassNoise::Params lowPassParams(const Params& p) {
    return LowPassNoise::Params{p.sigma, p.tau, p.dt};
  }
  static Params checked(const Params& p) {
    ProblemList problems("ValueScaledLowPassNoise::Params");
    LowPassNoise::validate(lowPassParams(p), problems);
    problems.requireFinite("v0", p.v0);
    problems.requireFinite("v1", p.v1);
    if (!(p.minScale >= 0.0 && p.minScale <= 1.0))
      problems.add("min_scale must be in [0, 1], got ", p.minScale);
    problems.throwIfAny();
    return p;
  }

  Params params_;
  LowPassNoise lowPass_;
};

static_assert(NoisePolicy<ValueScaledLowPassNoise, Vector<double, 3>>);

}  // namespace aegsbfn::examples

namespace aegsbfn::io {

/// The checkpoint record: LowPassNoise's (id, parameters, filter state), plus
/// the scaling's parameters when it is on.
template <>
struct NoiseCodec<examples::ValueScaledLowPassNoise> {
  using Noise = examples::ValueScaledLowPassNoise;
  using Base = NoiseCodec<LowPassNoise>;
  static constexpr const char* id = Base::id;
  using State = Base::State;
  static void parameters(const Noise& n, std::vector<NamedValue>& out) {
    Base::parameters(n.lowPass(), out);
    if (n.scaled()) {
      out.push_back({"noise.v0", n.params().v0});
      out.push_back({"noise.v1", n.params().v1});
      out.push_back({"noise.min_scale", n.params().minScale});
    }
  }
  static std::optional<std::string> firstNonFinite(const Noise& n) {
    return Base::firstNonFinite(n.lowPass());
  }
  static void write(ByteWriter& w, const Noise& n) { Base::write(w, n.lowPass()); }
  static State read(ByteReader& r, std::string_view prefix, Index actionDim) {
    return Base::read(r, prefix, actionDim);
  }
};

}  // namespace aegsbfn::io
