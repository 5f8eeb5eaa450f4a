// aegsbfn/core/policy_params.hpp - how a learner builds its policies (growth
// and noise) from their parameters and its own control period.
//
// A policy P is built from P::Params (an empty set when P has no Params)
// and, when its constructor takes one, the learner's control period dt:
//   P(params, dt)   a policy that counts time (AeGsbfnGrowth, LowPassNoise);
//   P(params)       a policy without a notion of time (AGsbfnGrowth);
//   P()             a policy without parameters (NoGrowth, NoNoise).
// The learner is the only owner of dt: it hands it to each policy it builds,
// so a policy's period cannot differ from the learner's.
#pragma once

#include <type_traits>

namespace aegsbfn {

namespace detail {
template <class P>
struct PolicyParamsOf {
  struct type {};  ///< a policy without parameters
};
template <class P>
requires requires {
  typename P::Params;
}
struct PolicyParamsOf<P> {
  using type = typename P::Params;
};
}  // namespace detail

/// The parameters a policy is built from: P::Params, or an empty struct.
template <class P>
using PolicyParams = typename detail::PolicyParamsOf<P>::type;

/// P(params, dt), P(params) or P(), whichever P has (in that order).
/// @param dt the learner's control period, s.
template <class P>
[[nodiscard]] P makePolicy(const PolicyParams<P>& params, double dt) {
  if constexpr (std::is_constructible_v<P, const PolicyParams<P>&, double>)
    return P(params, dt);
  else if constexpr (std::is_constructible_v<P, const PolicyParams<P>&>)
    return P(params);
  else
    return P();
}

}  // namespace aegsbfn
