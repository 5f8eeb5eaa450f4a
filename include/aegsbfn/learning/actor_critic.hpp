// aegsbfn/learning/actor_critic.hpp - the actor-critic learner of the paper
// (eqs. 1-7): a Gullapalli actor and a TD(lambda) critic, each over its own
// Gaussian softmax network with its own growth policy, plus a noise policy
// and the agent's random stream.
//
// One control step (docs/learning.md, "One control step"):
//   act(s(t))      actor evaluated at s(t); critic's V(s(t)) reused from the
//                  previous step (evaluated only when s(t) is new); n(t) drawn
//                  from the noise policy with V(s(t)); u(t) by eq. 1.
//   task step      -> r(t), s(t+1), terminal, truncated
//   learn(...)     critic evaluated at s(t+1) (skipped on a terminal step,
//                  V(s(t+1)) = 0); delta by eq. 2; then eq. 4 (actor), eq. 5
//                  and eq. 6 (critic, in the configured order); then each
//                  growth policy with h = delta (critic) and max_j |delta n_j|
//                  (actor); eq. 7: the step counter advances.
// A non-finite reward, next state or TD error skips the update (reliability
// rule L5): no weight, trace or growth state changes; the step is counted in
// counters().skippedUpdates.
// With fixed dimensions a step allocates no heap memory unless a growth
// policy adds a unit beyond the networks' reserved capacity.
//
// State, for checkpoints:
//   persistent - both networks (units, weights, ids, ages; mutable via
//                actorNetwork()/criticNetwork()), both growth policies
//                (state()/restore()), the noise policy (state()/restore()),
//                rng(), counters()/restoreCounters(), params().
//   trial-local - eligibility traces and activation traces (in the networks,
//                reset by beginTrial), the low-pass noise filter (reset by
//                beginTrial), s(t), V(s(t)), n(t), u(t) and the workspaces.
// A checkpoint taken between trials (inTrial() false) therefore needs only
// the persistent part: restore it into a freshly constructed agent (same
// Params, network shapes and policy parameters) and call beginTrial().
//
// The agent builds its growth and noise policies from their parameters and
// its own dt (core/policy_params.hpp), so every part runs on one control
// period.
//
// Thread safety: not thread-safe; one agent per thread. greedyAction() and
// value() use private scratch buffers and are therefore non-const.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/policy_params.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/learning/actor_critic_params.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/noise_policy.hpp"
#include "aegsbfn/learning/step_result.hpp"
#include "aegsbfn/learning/td_lambda_critic.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

/// The agent's counters (persistent).
struct ActorCriticCounters {
  std::uint64_t steps = 0;           ///< learn() calls, skipped ones included
  std::uint64_t trials = 0;          ///< beginTrial() calls
  std::uint64_t skippedUpdates = 0;  ///< learn() calls whose update was skipped (L5)
  friend bool operator==(const ActorCriticCounters&, const ActorCriticCounters&) = default;
};

/// @tparam StateDim state dimension (fixed > 0, or Dynamic).
/// @tparam ActionDim action dimension (fixed > 0, or Dynamic).
/// @tparam ActorGrowth growth policy of the actor network (GrowthPolicyFor);
///         default the paper's AE-GSBFN.
/// @tparam CriticGrowth growth policy of the critic network (GrowthPolicyFor);
///         default the actor's.
/// @tparam Noise exploration noise policy (NoisePolicy); default the paper's
///         low-pass filtered Gaussian noise.
/// @tparam Scalar float or double (network weights and arithmetic).
template <int StateDim, int ActionDim, class ActorGrowth = AeGsbfnGrowth,
          class CriticGrowth = ActorGrowth, class Noise = LowPassNoise, class Scalar = double>
class ActorCritic {
 public:
  using Actor = GullapalliActor<StateDim, ActionDim, ActorGrowth, Scalar>;
  using Critic = TdLambdaCritic<StateDim, CriticGrowth, Scalar>;
  using ActorNetwork = typename Actor::Network;
  using CriticNetwork = typename Critic::Network;
  using StateVector = Vector<Scalar, StateDim>;
  using ActionVector = Vector<Scalar, ActionDim>;
  using Params = ActorCriticParams;
  using Result = StepResult<Scalar>;
  using Counters = ActorCriticCounters;
  using NoisePolicyType = Noise;
  using ScalarType = Scalar;
  static constexpr int StateDimAtCompileTime = StateDim;
  static constexpr int ActionDimAtCompileTime = ActionDim;
  static_assert(NoisePolicy<Noise, ActionVector>,
                "ActorCritic: Noise must satisfy NoisePolicy<Noise, ActionVector>");

  using ActorGrowthParams = PolicyParams<ActorGrowth>;
  using CriticGrowthParams = PolicyParams<CriticGrowth>;
  using NoiseParams = PolicyParams<Noise>;

  /// Builds an agent from its parts; the policies are built here from their
  /// parameters and params.dt. Throws std::invalid_argument listing every
  /// problem of params (and the networks), else a policy's own message.
  /// @param params hyper-parameters (paper defaults).
  /// @param actorNetwork the policy network, ActionDim outputs (may hold units).
  /// @param criticNetwork the value network (same state dimension).
  /// @param actorGrowth, criticGrowth the growth policies' parameters.
  /// @param noise the exploration noise's parameters.
  /// @param rng the agent's random stream (every draw of n(t) comes from it).
  ActorCritic(Params params, ActorNetwork actorNetwork, CriticNetwork criticNetwork,
              const ActorGrowthParams& actorGrowth, const CriticGrowthParams& criticGrowth,
              const NoiseParams& noise, RandomStream rng)
      : params_(validated(std::move(params), actorNetwork, criticNetwork)),
        actor_(std::move(actorNetwork), makePolicy<ActorGrowth>(actorGrowth, params_.dt),
               params_.actor, params_.critic.gamma),
        critic_(std::move(criticNetwork), makePolicy<CriticGrowth>(criticGrowth, params_.dt),
                params_.critic),
        noise_(makePolicy<Noise>(noise, params_.dt)),
        rng_(rng),
        noiseBuffer_(ActionVector::Zero(actor_.actionDim())) {}

  /// The usual start: both networks empty (their growth policies allocate
  /// the units), the policies' parameters given (default: each policy's
  /// defaults, the paper's stand-up values), the agent's stream
  /// RandomStream(seed). For a fixed ActionDim; otherwise give the networks
  /// to the constructor above.
  /// @param actorShape, criticShape the shape matrices M of eq. 9.
  ActorCritic(Params params, typename ActorNetwork::Shape actorShape,
              typename CriticNetwork::Shape criticShape, std::uint64_t seed,
              const ActorGrowthParams& actorGrowth = {},
              const CriticGrowthParams& criticGrowth = {},
              const NoiseParams& noise = {}) requires(ActionDim > 0)
      : ActorCritic(std::move(params), ActorNetwork(std::move(actorShape)),
                    CriticNetwork(std::move(criticShape)), actorGrowth, criticGrowth, noise,
                    RandomStream(seed)) {}

  // ------------------------------------------------------------ the loop
  /// Starts a trial at s0: eligibility traces to 0, growth and noise
  /// policies' beginTrial, V(s0) evaluated; counters().trials + 1.
  /// @param s0 first state, stateDim() entries, finite (throws otherwise).
  template <class Derived>
  void beginTrial(const Eigen::MatrixBase<Derived>& s0) {
    critic_.beginTrial(s0);
    actor_.beginTrial();
    noise_.beginTrial(actor_.actionDim());
    ++counters_.trials;
    inTrial_ = true;
    acted_ = false;
  }

  /// u(t) for s(t) = s with exploration noise (eq. 1). Call once per step,
  /// then learn(). Throws std::logic_error outside a trial and
  /// std::invalid_argument for a wrong-sized or non-finite state.
  /// @param s the current state (normally the previous step's next state).
  template <class Derived>
  const ActionVector& act(const Eigen::MatrixBase<Derived>& s) {
    if (!inTrial_)
      throw std::logic_error("ActorCritic::act: no trial in progress; call beginTrial(s0) first");
    if (!critic_.isCurrent(s)) critic_.evaluate(s);
    noise_.sample(rng_, double(critic_.value()), noiseBuffer_);
    acted_ = true;
    return actor_.act(s, noiseBuffer_);
  }

  /// Learns from the outcome of the last act(): eqs. 2, 4, 5, 6, then the
  /// growth policies. A terminal step uses V(s(t+1)) = 0 and does not
  /// evaluate next; a truncated one bootstraps. Either ends the trial.
  /// @param reward r(t).
  /// @param next s(t+1), stateDim() entries (non-finite entries skip the update).
  /// @param terminal the trial failed at s(t+1).
  /// @param truncated the trial hit a limit at s(t+1).
  /// Throws std::logic_error without a preceding act(), std::invalid_argument
  /// for a wrong-sized state.
  template <class Derived>
  Result learn(double reward, const Eigen::MatrixBase<Derived>& next, bool terminal,
               bool truncated) {
    if (!acted_) throw std::logic_error("ActorCritic::learn: call act(s) before learn()");
    if (next.size() != critic_.network().stateDim())
      throwInvalidArgument("ActorCritic::learn", "expected a next state of ",
                           critic_.network().stateDim(), " entries, got ", next.size());
    acted_ = false;
    ++counters_.steps;
    Result result;
    result.value = critic_.value();
    result.trialEnded = terminal || truncated;
    if (result.trialEnded) inTrial_ = false;

    const Scalar r = Scalar(reward);
    if (!std::isfinite(r) || !next.allFinite()) {
      critic_.setTerminalNext();
      result.delta = std::numeric_limits<Scalar>::quiet_NaN();
      return skip(result);
    }
    if (terminal)
      critic_.setTerminalNext();
    else
      critic_.evaluateNext(next);
    result.nextValue = critic_.nextValue();
    const Scalar delta = critic_.tdError(r);
    result.delta = delta;
    if (!std::isfinite(delta)) {
      critic_.setTerminalNext();
      return skip(result);
    }

    actor_.update(delta);   // eq. 4
    critic_.update(delta);  // eqs. 5, 6
    result.criticGrowth = critic_.grow(delta);
    result.actorGrowth = actor_.grow(delta);
    if (!terminal) critic_.advance();
    return result;
  }

  /// u = u_max g(W^T b(s)), no noise; does not touch the trial.
  template <class Derived>
  [[nodiscard]] ActionVector greedyAction(const Eigen::MatrixBase<Derived>& s) {
    return actor_.greedyAction(s);
  }

  /// V(s) (eq. 3); does not touch the trial.
  template <class Derived>
  [[nodiscard]] Scalar value(const Eigen::MatrixBase<Derived>& s) {
    return critic_.valueAt(s);
  }

  /// Sets ActorCriticParams::actor.lambda (the opt-in actor trace, decay
  /// gamma * lambda per step). Call between trials (the trace restarts at
  /// the next beginTrial). Throws std::invalid_argument outside [0, 1] or if
  /// gamma * lambda = 1; nothing changes then.
  void setActorLambda(double lambda) {
    actor_.setLambda(lambda, params_.critic.gamma);
    params_.actor.lambda = lambda;
  }

  // ------------------------------------------------------------ state access
  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] Index stateDim() const noexcept { return critic_.network().stateDim(); }
  [[nodiscard]] Index actionDim() const noexcept { return actor_.actionDim(); }

  [[nodiscard]] Actor& actor() noexcept { return actor_; }
  [[nodiscard]] const Actor& actor() const noexcept { return actor_; }
  [[nodiscard]] Critic& critic() noexcept { return critic_; }
  [[nodiscard]] const Critic& critic() const noexcept { return critic_; }
  [[nodiscard]] ActorNetwork& actorNetwork() noexcept { return actor_.network(); }
  [[nodiscard]] const ActorNetwork& actorNetwork() const noexcept { return actor_.network(); }
  [[nodiscard]] CriticNetwork& criticNetwork() noexcept { return critic_.network(); }
  [[nodiscard]] const CriticNetwork& criticNetwork() const noexcept { return critic_.network(); }
  [[nodiscard]] ActorGrowth& actorGrowth() noexcept { return actor_.growth(); }
  [[nodiscard]] const ActorGrowth& actorGrowth() const noexcept { return actor_.growth(); }
  [[nodiscard]] CriticGrowth& criticGrowth() noexcept { return critic_.growth(); }
  [[nodiscard]] const CriticGrowth& criticGrowth() const noexcept { return critic_.growth(); }
  [[nodiscard]] Noise& noise() noexcept { return noise_; }
  [[nodiscard]] const Noise& noise() const noexcept { return noise_; }
  [[nodiscard]] RandomStream& rng() noexcept { return rng_; }
  [[nodiscard]] const RandomStream& rng() const noexcept { return rng_; }
  [[nodiscard]] const Counters& counters() const noexcept { return counters_; }
  void restoreCounters(const Counters& c) noexcept { counters_ = c; }

  /// Learning time t = steps * dt, s (eq. 7).
  [[nodiscard]] double time() const noexcept { return double(counters_.steps) * params_.dt; }
  /// A trial has begun and not yet ended by a terminal or truncated step.
  [[nodiscard]] bool inTrial() const noexcept { return inTrial_; }
  /// V(s(t)) at the current state (trial-local).
  [[nodiscard]] Scalar currentValue() const noexcept { return critic_.value(); }

 private:
  Result skip(Result result) {
    ++counters_.skippedUpdates;
    result.skipped = true;
    return result;
  }

  static Params validated(Params params, const ActorNetwork& actorNetwork,
                          const CriticNetwork& criticNetwork) {
    ProblemList problems("ActorCritic::Params");
    params.validate(problems, actorNetwork.outDim());
    if (actorNetwork.stateDim() != criticNetwork.stateDim())
      problems.add("actor network state dimension ", actorNetwork.stateDim(),
                   " differs from critic network state dimension ", criticNetwork.stateDim());
    problems.throwIfAny();
    return params;
  }

  Params params_;
  Actor actor_;
  Critic critic_;
  Noise noise_;
  RandomStream rng_;
  ActionVector noiseBuffer_;
  Counters counters_;
  bool inTrial_ = false;
  bool acted_ = false;
};

/// The paper's learner: AE-GSBFN growth (allocation and elimination) in
/// both networks, low-pass Gaussian noise. One line for a third-party task:
/// `aegsbfn::AeGsbfnAgent<8, 3> agent({}, actorShape, criticShape, seed);`
template <int StateDim, int ActionDim, class Noise = LowPassNoise, class Scalar = double>
using AeGsbfnAgent = ActorCritic<StateDim, ActionDim, AeGsbfnGrowth, AeGsbfnGrowth, Noise, Scalar>;

/// The paper's comparison: A-GSBFN growth (allocation only, Morimoto & Doya).
template <int StateDim, int ActionDim, class Noise = LowPassNoise, class Scalar = double>
using AGsbfnAgent = ActorCritic<StateDim, ActionDim, AGsbfnGrowth, AGsbfnGrowth, Noise, Scalar>;

}  // namespace aegsbfn
