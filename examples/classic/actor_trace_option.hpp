// examples/classic/actor_trace_option.hpp - the config key agent.actor_lambda
// of the classic programs: the library's opt-in actor eligibility trace
// (ActorCriticParams::actorLambda; not in the paper, whose eq. 4 has none).
//
// With actor_lambda > 0 the actor credits a TD error also to the noise of the
// steps before, decayed by gamma * actor_lambda per step (Doya 2000's
// continuous actor-critic keeps such a trace); 0 is eq. 4 as the paper has
// it. The front end's AgentConfig has no such key, so each classic Setup
// declares it here and applies it in its beforeTraining hook (after a
// --resume checkpoint is loaded; the trace itself is trial-local).
//
// Thread safety: plain data.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::examples {

struct ActorTraceOption {
  double lambda = 0.0;  ///< agent.actor_lambda, in [0, 1]

  void declare(ParameterTable& t) {
    t.add("agent.actor_lambda", &lambda,
          "actor eligibility trace: decay gamma * actor_lambda per step (0: none, the paper's "
          "eq. 4; not in the paper)");
  }

  /// Sets the agent's actor trace; a bad value is a usage error (exit 2).
  template <class Agent>
  void apply(Agent& agent) const {
    try {
      agent.setActorLambda(lambda);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("agent.actor_lambda: ") + e.what());
    }
  }
};

}  // namespace aegsbfn::examples
