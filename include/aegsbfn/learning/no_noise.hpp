// aegsbfn/learning/no_noise.hpp - the do-nothing noise policy: n(t) = 0 in
// paper eq. 1, so the actor acts greedily and (eq. 4 being proportional to
// n) does not learn. Use it for evaluation runs; copy this file to write your
// own noise policy.
//
// Thread safety: stateless.
#pragma once

#include <Eigen/Core>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/noise_policy.hpp"

namespace aegsbfn {

class NoNoise {
 public:
  /// No mutable state (kept so that checkpoints treat every policy alike).
  struct State {
    friend bool operator==(const State&, const State&) = default;
  };

  void beginTrial(Index /*actionDim*/) noexcept {}

  /// @param rng the agent's stream (not used: no draw is made).
  /// @param value V(s(t)) (not used).
  /// @param out n(t), set to zero.
  template <class Derived>
  void sample(RandomStream& /*rng*/, double /*value*/, Eigen::MatrixBase<Derived>& out) const {
    out.setZero();
  }

  [[nodiscard]] State state() const noexcept { return {}; }
  void restore(const State& /*state*/) noexcept {}
};

static_assert(NoisePolicy<NoNoise, Vector<double, 3>>);
static_assert(NoisePolicy<NoNoise, Vector<float, Dynamic>>);

}  // namespace aegsbfn
