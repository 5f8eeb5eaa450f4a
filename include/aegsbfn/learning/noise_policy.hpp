// aegsbfn/learning/noise_policy.hpp - the NoisePolicy concept: where the
// actor's exploration noise n(t) of paper eq. 1 comes from.
//
//   u_j(t) = u_max_j * g( sum_i w_ij b_i(s(t)) + n_j(t) )            (eq. 1)
//
// n(t) is added to the actor's output before the squashing function g, and
// the same n(t) drives the actor update (eq. 4), so a policy only produces
// numbers: it never sees the networks. It draws from the agent's
// RandomStream (so the agent's seed fixes every draw) and may read V(s(t)),
// the critic's value at the current state (Doya's value-scaled noise does).
//
// A policy provides:
//   beginTrial(actionDim)        reset any trial-local state (filters);
//   sample(rng, value, out)      write n(t) into out (actionDim entries);
//   State / state() / restore()  its whole mutable state, for checkpoints.
//
// Policies: NoNoise (greedy; copy it to write your own), WhiteGaussianNoise,
// ValueScaledNoise (Doya 2000), LowPassNoise (Morimoto & Doya).
#pragma once

#include <concepts>

#include <Eigen/Core>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// N is a noise policy that can fill action vectors of type ActionVector.
template <class N, class ActionVector = Vector<double, Dynamic>>
concept NoisePolicy = std::movable<N> &&
    requires(N& noise, const N& cnoise, RandomStream& rng, ActionVector& out, double value,
             Index actionDim, const typename N::State& state) {
  typename N::State;
  /// Called by the agent at the start of each trial.
  { noise.beginTrial(actionDim) } -> std::same_as<void>;
  /// n(t) into out; value is V(s(t)) from the critic.
  { noise.sample(rng, value, out) } -> std::same_as<void>;
  { cnoise.state() } -> std::convertible_to<typename N::State>;
  { noise.restore(state) } -> std::same_as<void>;
};

}  // namespace aegsbfn
