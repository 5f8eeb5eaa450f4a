// aegsbfn/learning/actor_critic_params.hpp - the hyper-parameters of the
// actor-critic learner (paper eqs. 1-7), composed of its parts' own.
//
//   critic  TdLambdaParams: gamma 0.9, beta 0.02, lambda 0.6 (eqs. 2, 5, 6)
//   actor   GullapalliParams: alpha 0.1, u_max pi/36 rad per step (eqs. 1, 4)
//   dt      0.01 s, the control period (eq. 7)
// Each default is written once, in its part's struct; the values are those of
// both experiments of the chapter (§4.1, §4.2; u_max is the stand-up's).
// The learner owns dt and the discount: it hands dt to the policies that
// count time (growth, noise; core/policy_params.hpp) and gamma to the actor
// (its opt-in trace decays by gamma * actor.lambda), so no part can hold a
// value of its own. The struct is validated once, when an ActorCritic is
// built, and every problem is reported in one message.
#pragma once

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"
#include "aegsbfn/learning/td_lambda_critic.hpp"

namespace aegsbfn {

struct ActorCriticParams {
  TdLambdaParams critic;   ///< gamma, beta, lambda, trace order
  GullapalliParams actor;  ///< alpha, u_max, the opt-in actor trace lambda
  double dt = 0.01;        ///< control period (eq. 7), s, > 0

  /// Adds every problem to the list.
  /// @param actionDim the actor's action dimension (for u_max).
  void validate(ProblemList& problems, Index actionDim) const {
    critic.validate(problems);
    actor.validate(problems, actionDim, critic.gamma);
    problems.requirePositive("dt", dt);
  }
};

}  // namespace aegsbfn
