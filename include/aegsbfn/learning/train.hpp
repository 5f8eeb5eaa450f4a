// aegsbfn/learning/train.hpp - the trial loop: run an actor-critic agent on a
// Task for a number of trials, with callbacks at each step and at each trial
// end, and per-trial statistics.
//
//   train(agent, task, options, callbacks...)
//
// Each trial: s0 = task.reset(rng_k); agent.beginTrial(s0); then until the
// task reports terminal or truncated (or options.maxStepsPerTrial is
// reached, which counts as truncated, i.e. bootstraps): u = agent.act(s),
// transition = task.step(u), agent.learn(...). A next state with a NaN or
// Inf entry ends the trial after the (skipped) update: TrialStats::aborted.
//
// Reset randomness: trial k (k = the agent's counters().trials before the
// trial, counted across calls and restored with a checkpoint) resets the
// task with RandomStream(options.seed, options.resetStream).split(k), the
// stream id being kTaskResetStream unless set (greedy evaluation,
// evaluate.hpp, uses its own). A trial's
// start therefore depends only on (seed, k), and training N trials, saving,
// loading and training N more starts the same trials as 2N straight. The
// agent's own stream (exploration noise) is separate; build it with
// RandomStream(seed) (stream 0) so the two never coincide.
//
// Callbacks are told apart by what they accept:
//   f(const StepInfo<Agent, Task>&)  - after every learn();
//   f(const TrialStats&)             - after every trial.
// A callback may return void, bool (false stops) or TrainControl
// (TrainControl::Stop stops). A stop requested by a step callback ends the
// trial at once (stats then have terminal = truncated = false) and the
// trial-end callbacks still run for it.
//
// Thread safety: runs on the calling thread; agent and task must not be used
// elsewhere meanwhile.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/learning/step_result.hpp"
#include "aegsbfn/learning/task.hpp"

namespace aegsbfn {

/// Stream id of the task-reset streams (see the header comment).
inline constexpr std::uint64_t kTaskResetStream = 0x7461736B;  // "task"

/// What a callback may return to steer the loop.
enum class TrainControl { Continue, Stop };

struct TrainOptions {
  Index trials = 100;          ///< trials to run in this call, >= 0
  Index maxStepsPerTrial = 0;  ///< extra step limit per trial (0: only the task's own)
  std::uint64_t seed = 0;      ///< root seed of the task-reset streams
  /// Stream id of the task-reset streams: kTaskResetStream for learning;
  /// evaluateGreedy (evaluate.hpp) runs its episodes on kEvalStream.
  std::uint64_t resetStream = kTaskResetStream;

  void validate(ProblemList& problems) const {
    if (trials < 0) problems.add("trials must be >= 0, got ", trials);
    if (maxStepsPerTrial < 0)
      problems.add("maxStepsPerTrial must be >= 0 (0 = no limit), got ", maxStepsPerTrial);
  }
};

/// Statistics of one trial.
struct TrialStats {
  std::uint64_t trial = 0;           ///< global trial index (agent's count before the trial)
  double trialReturn = 0.0;          ///< sum of the rewards r(t) of this trial
  Index length = 0;                  ///< control steps in this trial
  std::optional<bool> success;       ///< task.success() after the trial; empty without the hook
  bool terminal = false;             ///< ended by failure
  bool truncated = false;            ///< ended by a limit (task's or maxStepsPerTrial)
  bool aborted = false;              ///< ended because the task returned a non-finite state
  Index actorUnits = 0;              ///< actor network units at the end of the trial
  Index criticUnits = 0;             ///< critic network units at the end of the trial
  std::uint64_t allocations = 0;     ///< units added in this trial, actor + critic
  std::uint64_t eliminations = 0;    ///< units removed in this trial, actor + critic
  GrowthCounters actorGrowth;        ///< actor policy's cumulative counters after the trial
  GrowthCounters criticGrowth;       ///< critic policy's cumulative counters after the trial
  std::uint64_t skippedUpdates = 0;  ///< updates skipped in this trial (L5)
  std::uint64_t totalSteps = 0;      ///< the agent's cumulative step count after the trial
  double wallSeconds = 0.0;          ///< wall-clock time of this trial, s (not deterministic)
};

/// What a step callback sees (references valid during the call only).
template <class Agent, class T>
struct StepInfo {
  std::uint64_t trial;                              ///< global trial index
  Index step;                                       ///< step within the trial, from 0
  const typename T::State& state;                   ///< s(t)
  const typename Agent::ActionVector& action;       ///< u(t)
  const Transition<typename T::State>& transition;  ///< r(t), s(t+1), flags from the task
  const typename Agent::Result& result;             ///< what learn() did
};

/// The outcome of a train() call.
struct TrainResult {
  Index trials = 0;         ///< trials run (completed or stopped) in this call
  std::uint64_t steps = 0;  ///< control steps in this call
  bool stopped = false;     ///< a callback asked to stop
};

namespace detail {

template <class R>
bool wantsStop(R&& r) {
  if constexpr (std::is_same_v<std::decay_t<R>, bool>)
    return !r;
  else if constexpr (std::is_same_v<std::decay_t<R>, TrainControl>)
    return r == TrainControl::Stop;
  else
    static_assert(sizeof(R) == 0, "train: a callback must return void, bool or TrainControl");
}

template <class F, class Arg>
bool invokeIfAccepts(F& f, const Arg& arg) {
  if constexpr (std::is_invocable_v<F&, const Arg&>) {
    if constexpr (std::is_void_v<std::invoke_result_t<F&, const Arg&>>) {
      f(arg);
      return false;
    } else {
      return wantsStop(f(arg));
    }
  } else {
    return false;
  }
}

// Passes the agent's action to the task, converting the scalar type if they differ.
template <Task T, class A>
Transition<typename T::State> stepTask(T& task, const A& action) {
  if constexpr (std::is_same_v<A, typename T::Action>)
    return task.step(action);
  else
    return task.step(typename T::Action(action.template cast<typename T::Action::Scalar>()));
}

template <class F, class StepArg>
inline constexpr bool isCallback =
    std::is_invocable_v<F&, const StepArg&> || std::is_invocable_v<F&, const TrialStats&>;

}  // namespace detail

/// Runs options.trials trials of agent on task.
/// @param agent an ActorCritic (or anything with its beginTrial/act/learn API).
/// @param task a Task whose State matches the agent's state dimension.
/// @param options validated here (std::invalid_argument listing every problem).
/// @param callbacks step and/or trial-end callbacks, see the header comment.
template <class Agent, Task T, class... Callbacks>
TrainResult train(Agent& agent, T& task, const TrainOptions& options, Callbacks&&... callbacks) {
  using Info = StepInfo<Agent, T>;
  static_assert((detail::isCallback<std::remove_reference_t<Callbacks>, Info> && ...),
                "train: every callback must accept const StepInfo<Agent, Task>& or "
                "const TrialStats&");
  {
    ProblemList problems("TrainOptions");
    options.validate(problems);
    problems.throwIfAny();
  }
  using Clock = std::chrono::steady_clock;
  TrainResult out;
  const RandomStream resetRoot(options.seed, options.resetStream);

  for (Index k = 0; k < options.trials && !out.stopped; ++k) {
    const auto start = Clock::now();
    TrialStats stats;
    stats.trial = agent.counters().trials;
    const GrowthCounters actorBefore = agent.actorGrowth().counters();
    const GrowthCounters criticBefore = agent.criticGrowth().counters();
    const std::uint64_t skippedBefore = agent.counters().skippedUpdates;

    RandomStream resetRng = resetRoot.split(stats.trial);
    typename T::State state = task.reset(resetRng);
    agent.beginTrial(state);
    for (Index step = 0;; ++step) {
      const auto& action = agent.act(state);
      const Transition<typename T::State> tr = detail::stepTask(task, action);
      const bool limit = options.maxStepsPerTrial > 0 && step + 1 >= options.maxStepsPerTrial;
      const bool truncated = tr.truncated || (limit && !tr.terminal);
      const auto result = agent.learn(tr.reward, tr.next, tr.terminal, truncated);
      ++stats.length;
      ++out.steps;
      stats.trialReturn += tr.reward;
      bool stop = false;
      if constexpr (sizeof...(Callbacks) > 0) {
        const Info info{stats.trial, step, state, action, tr, result};
        ((stop = detail::invokeIfAccepts(callbacks, info) || stop), ...);
      }
      if (tr.terminal) {
        stats.terminal = true;
      } else if (truncated) {
        stats.truncated = true;
      } else if (!tr.next.allFinite()) {
        stats.aborted = true;
      }
      if (stop) out.stopped = true;
      if (stats.terminal || stats.truncated || stats.aborted || stop) break;
      state = tr.next;
    }
    if constexpr (requires { bool(task.success()); }) stats.success = bool(task.success());
    stats.actorUnits = agent.actorNetwork().units();
    stats.criticUnits = agent.criticNetwork().units();
    stats.actorGrowth = agent.actorGrowth().counters();
    stats.criticGrowth = agent.criticGrowth().counters();
    stats.allocations = (stats.actorGrowth.allocations - actorBefore.allocations) +
                        (stats.criticGrowth.allocations - criticBefore.allocations);
    stats.eliminations = (stats.actorGrowth.eliminations - actorBefore.eliminations) +
                         (stats.criticGrowth.eliminations - criticBefore.eliminations);
    stats.skippedUpdates = agent.counters().skippedUpdates - skippedBefore;
    stats.totalSteps = agent.counters().steps;
    stats.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    ++out.trials;
    if constexpr (sizeof...(Callbacks) > 0) {
      bool stopAfter = false;
      ((stopAfter = detail::invokeIfAccepts(callbacks, stats) || stopAfter), ...);
      if (stopAfter) out.stopped = true;
    }
  }
  return out;
}

}  // namespace aegsbfn
