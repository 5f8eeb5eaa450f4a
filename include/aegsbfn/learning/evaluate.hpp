// aegsbfn/learning/evaluate.hpp - greedy evaluation of an actor-critic
// agent: episodes with the actor's noise-free output u = u_max g(W^T b(s))
// (eq. 1 with n(t) = 0) and no learning, run by train()'s own trial loop
// through GreedyView, so an evaluation episode steps, ends and counts
// exactly as a learning trial does.
//
//   EvalResult r = evaluateGreedy(agent, task, episodes, seed);
//
// Episode k starts from task.reset(RandomStream(seed, kEvalStream).split(k)),
// a stream apart from the learning trials' (kTaskResetStream), so an
// evaluation never replays a training start; a task whose reset draws from
// the stream (perturbed starts) gets the same starts at every evaluation.
// A task whose learning starts differ from the start it is judged on may
// provide `bool setEvaluation(bool on)` (returning the previous setting):
// the episodes run with it on, and the previous setting is restored after
// (also when an episode throws).
// The agent is not changed: greedyAction() reads the actor only, and the
// agent's counters, traces, noise and random stream are untouched, so
// evaluating between trials leaves the learning run bit for bit as it is.
//
// Thread safety: runs on the calling thread; agent and task must not be used
// elsewhere meanwhile.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/learning/train.hpp"

namespace aegsbfn {

/// Stream id of the greedy-evaluation resets ("eval").
inline constexpr std::uint64_t kEvalStream = 0x6576616C;

/// An agent's greedy policy with train()'s agent interface: act() is
/// greedyAction(), learn() learns nothing. It keeps its own counters (trial
/// k of the view is evaluation episode k) and reports the agent's networks
/// and growth policies, which it never changes.
template <class Agent>
class GreedyView {
 public:
  using ActionVector = typename Agent::ActionVector;
  using Result = typename Agent::Result;

  explicit GreedyView(Agent& agent) : agent_(&agent) {}

  template <class Derived>
  void beginTrial(const Eigen::MatrixBase<Derived>& /*s0*/) {
    ++counters_.trials;
  }
  template <class Derived>
  const ActionVector& act(const Eigen::MatrixBase<Derived>& s) {
    action_ = agent_->greedyAction(s);
    return action_;
  }
  template <class Derived>
  Result learn(double /*reward*/, const Eigen::MatrixBase<Derived>& /*next*/, bool terminal,
               bool truncated) {
    ++counters_.steps;
    Result r;
    r.trialEnded = terminal || truncated;
    return r;
  }

  [[nodiscard]] const ActorCriticCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const auto& actorGrowth() const noexcept { return agent_->actorGrowth(); }
  [[nodiscard]] const auto& criticGrowth() const noexcept { return agent_->criticGrowth(); }
  [[nodiscard]] const auto& actorNetwork() const noexcept { return agent_->actorNetwork(); }
  [[nodiscard]] const auto& criticNetwork() const noexcept { return agent_->criticNetwork(); }

 private:
  Agent* agent_;
  ActorCriticCounters counters_;
  ActionVector action_;
};

/// Greedy-evaluation statistics (the Stable-Baselines3 EvalCallback's:
/// mean and standard deviation of the episode returns, mean episode length,
/// success rate).
struct EvalResult {
  std::int64_t episodes = 0;
  double meanReturn = std::nan("");  ///< NaN without episodes
  double stdReturn = std::nan("");   ///< population standard deviation
  double meanLength = std::nan("");  ///< control steps
  std::int64_t successes = 0;        ///< episodes whose task.success() held (0 without the hook)
  std::vector<double> returns;       ///< per episode
  std::vector<Index> lengths;        ///< per episode
  std::vector<bool> succeeded;       ///< per episode

  /// successes / episodes (NaN without episodes).
  [[nodiscard]] double successRate() const noexcept {
    return episodes > 0 ? double(successes) / double(episodes) : std::nan("");
  }
};

/// Runs n greedy episodes of agent on task (see the file comment).
/// @param n episodes, >= 0 (0: an empty result).
/// @param seed root seed of the evaluation streams (the run's seed).
/// @param stream stream id of the resets (kEvalStream).
template <class Agent, Task T>
EvalResult evaluateGreedy(Agent& agent, T& task, std::int64_t n, std::uint64_t seed,
                          std::uint64_t stream = kEvalStream) {
  EvalResult r;
  r.episodes = n > 0 ? n : 0;
  if (n <= 0) return r;
  struct EvaluationStarts {  // setEvaluation(true) for the episodes, restored after
    T& task;
    bool previous = false;
    explicit EvaluationStarts(T& t) : task(t) {
      if constexpr (HasEvaluationStarts<T>) previous = task.setEvaluation(true);
    }
    ~EvaluationStarts() {
      if constexpr (HasEvaluationStarts<T>) task.setEvaluation(previous);
    }
    EvaluationStarts(const EvaluationStarts&) = delete;
    EvaluationStarts& operator=(const EvaluationStarts&) = delete;
  } starts(task);
  GreedyView<Agent> view(agent);
  TrainOptions options;
  options.trials = Index(n);
  options.seed = seed;
  options.resetStream = stream;
  train(view, task, options, [&](const TrialStats& s) {
    r.returns.push_back(s.trialReturn);
    r.lengths.push_back(s.length);
    const bool ok = s.success.value_or(false);
    r.succeeded.push_back(ok);
    r.successes += ok ? 1 : 0;
  });
  double mean = 0.0, length = 0.0;
  for (std::size_t k = 0; k < r.returns.size(); ++k) {
    mean += r.returns[k];
    length += double(r.lengths[k]);
  }
  mean /= double(n);
  double var = 0.0;
  for (double v : r.returns) var += (v - mean) * (v - mean);
  r.meanReturn = mean;
  r.stdReturn = std::sqrt(var / double(n));
  r.meanLength = length / double(n);
  return r;
}

}  // namespace aegsbfn
