// aegsbfn/learning/actor_critic_params.hpp - the hyper-parameters of the
// actor-critic learner (paper eqs. 1-7), with the paper's defaults.
//
// Defaults are the values of both experiments of the chapter (§4.1, §4.2):
// gamma 0.9, alpha 0.1, beta 0.02, lambda 0.6, dt 0.01 s, and the stand-up
// action bound u_max = pi/36 rad per step. The struct is validated once, when
// an ActorCritic is built, and every problem is reported in one message.
#pragma once

#include <cmath>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"
#include "aegsbfn/learning/td_lambda_critic.hpp"

namespace aegsbfn {

struct ActorCriticParams {
  double gamma = 0.9;   ///< discount per control step (eq. 2), in [0, 1]
  double alpha = 0.1;   ///< actor learning rate (eq. 4), >= 0
  double beta = 0.02;   ///< critic learning rate (eq. 5), >= 0
  double lambda = 0.6;  ///< eligibility-trace decay (eq. 6), in [0, 1]
  double dt = 0.01;     ///< control period (eq. 7), s, > 0
  /// u_max_j (eq. 1), action units: one entry for every dimension, or one per
  /// dimension. Default pi/36 (the stand-up experiment, rad per step).
  std::vector<double> uMax{3.14159265358979323846 / 36.0};
  /// Opt-in actor eligibility trace (not in the paper): the actor's trace
  /// decays by gamma * actorLambda per step (GullapalliParams::traceDecay),
  /// in [0, 1]; 0 (default): eq. 4 as the paper has it.
  double actorLambda = 0.0;
  /// Order of eqs. 5 and 6 within a step (default: the paper's).
  TraceUpdateOrder traceOrder = TraceUpdateOrder::AfterValueUpdate;

  [[nodiscard]] TdLambdaParams critic() const {
    return TdLambdaParams{gamma, beta, lambda, traceOrder};
  }
  [[nodiscard]] GullapalliParams actor() const {
    return GullapalliParams{alpha, uMax, gamma * actorLambda};
  }

  /// Adds every problem to the list.
  /// @param actionDim the actor's action dimension (for uMax).
  void validate(ProblemList& problems, Index actionDim) const {
    critic().validate(problems);
    GullapalliParams a = actor();
    if (!(actorLambda >= 0.0 && actorLambda <= 1.0)) {
      problems.add("actorLambda must be in [0, 1], got ", actorLambda);
      a.traceDecay = 0.0;
    }
    a.validate(problems, actionDim);
    problems.requirePositive("dt", dt);
  }
};

}  // namespace aegsbfn
