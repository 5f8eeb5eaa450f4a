// aegsbfn/learning/success_settling.hpp - exploration that settles as the
// learner succeeds (not in the paper; the chapter does not define its noise):
// a per-trial factor m for the exploration noise n(t) of eq. 1,
//
//   m = 1 - (1 - floor) * S / window,
//
// S the number of successful trials among the last `window` trials (trials
// before the first count as failures, so a few early successes barely move
// m). With every recent trial a success the noise is `floor` times its
// usual size; with none it is unchanged. Since eq. 4 correlates the same
// n(t) with the TD error, the actor's learning slows by the same factor:
// a controller that succeeds stops being rewritten by its own exploration,
// and one that starts failing gets its full exploration back.
//
// floor = 1 (the default) is off: m = 1 always, and a noise policy that
// skips a factor of exactly 1 (ValueScaledLowPassNoise::setTrialScale) then
// draws and learns bit for bit as without it.
//
// Use: after each trial, record(success) and hand scale() to the noise
// policy (settlingCallback() below is that train() trial callback). The
// schedule's whole state is the success flags of the last `window` trials;
// after a resume, record the finished trials' flags again in order
// (monitor.csv holds them).
//
// Greedy gating (settleOnGreedyEpisode, greedySettlingCallback): the
// outcomes recorded are not the learning trials' but those of one greedy
// episode (evaluate.hpp) run after every N-th trial. The exploring trials'
// successes understate a controller whose own noise topples it, and a few
// lucky exploring successes overstate one that has not been found: the
// greedy episode asks the question the settling is about, whether the
// actor itself succeeds. The greedy episode does not change the agent
// (evaluateGreedy), so only the scale it sets changes the learning run.
//
// Checks of several episodes (settleOnGreedyCheck; ours): a check may be
// more than one greedy episode, for example one from the learning start and
// a few from perturbed starts drawn anew for each check. Every episode is
// one recorded outcome, in order, so m falls only as far as the share of
// the check's starts the controller masters: a controller that stands from
// the learning start alone keeps part of its exploration, and eq. 4 keeps
// learning from it until the perturbed starts stand too.
//
// Ending learning on a kept controller (greedySettlingCallback's
// stopWhenKept K; ours): learning ends after the trial whose greedy episode
// is the K-th success in a row (successesInARow()). With floor 0 and
// window 1 (the lock) the (K - 1) N trials before the stop run without
// noise, so eq. 4 does not move the actor in them; later trials could only
// lose the controller (an elimination changes the actor).
//
// Thread safety: one schedule per agent; not shared.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/evaluate.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/learning/train.hpp"

namespace aegsbfn {

class SuccessSettling {
 public:
  struct Params {
    Index window = 100;  ///< trials the success rate is taken over, >= 1
    double floor = 1.0;  ///< m when every trial of the window succeeded, in [0, 1]; 1: off
  };

  SuccessSettling() : SuccessSettling(Params{}) {}
  /// Throws std::invalid_argument listing every problem of params.
  explicit SuccessSettling(Params params) : params_(params) {
    ProblemList problems("SuccessSettling::Params");
    if (params_.window < 1) problems.add("window must be >= 1 trial, got ", params_.window);
    if (!(params_.floor >= 0.0 && params_.floor <= 1.0))
      problems.add("floor must be in [0, 1] (1: off), got ", params_.floor);
    problems.throwIfAny();
    flags_.assign(std::size_t(params_.window), false);
  }

  /// Adds the outcome of the trial that just ended.
  void record(bool success) {
    const std::size_t slot = std::size_t(trials_ % std::uint64_t(params_.window));
    successes_ += Index(success) - Index(flags_[slot]);
    flags_[slot] = success;
    ++trials_;
    inARow_ = success ? inARow_ + 1 : 0;
  }

  /// m, see the file comment; exactly 1 when off or before any success.
  [[nodiscard]] double scale() const noexcept {
    if (successes_ == 0) return 1.0;
    return 1.0 - (1.0 - params_.floor) * double(successes_) / double(params_.window);
  }

  /// floor < 1.
  [[nodiscard]] bool enabled() const noexcept { return params_.floor < 1.0; }
  /// S: successes among the last `window` recorded trials.
  [[nodiscard]] Index successes() const noexcept { return successes_; }
  /// Trials recorded in all.
  [[nodiscard]] std::uint64_t trials() const noexcept { return trials_; }
  /// Successes in a row up to the last recorded outcome (0 after a failure).
  [[nodiscard]] std::uint64_t successesInARow() const noexcept { return inARow_; }
  /// The stop rule: k > 0 and at least k successes in a row (k <= 0: never).
  [[nodiscard]] bool keptFor(std::int64_t k) const noexcept {
    return k > 0 && inARow_ >= std::uint64_t(k);
  }
  [[nodiscard]] const Params& params() const noexcept { return params_; }

 private:
  Params params_;
  std::vector<bool> flags_;  // ring of the last `window` outcomes
  Index successes_ = 0;
  std::uint64_t trials_ = 0;
  std::uint64_t inARow_ = 0;
};

/// The train() trial callback that records each trial's success (a task
/// without success() counts as failing) and sets the agent's noise trial
/// scale: agent.noise().setTrialScale(settling.scale()).
/// @param settling, agent must outlive the callback.
template <class Agent>
[[nodiscard]] auto settlingCallback(SuccessSettling& settling, Agent& agent) {
  return [&settling, &agent](const TrialStats& stats) {
    settling.record(stats.success.value_or(false));
    agent.noise().setTrialScale(settling.scale());
  };
}

/// Greedy gating over a check of several episodes, one step: when `trial`
/// (1-based, the trials finished) is a multiple of `every`, calls check()
/// (any callable returning the EvalResult of greedy episodes, for example
/// one from the learning start and a few from perturbed starts), records
/// each episode's outcome in order (EvalResult::succeeded) and sets the
/// agent's noise trial scale. Returns the check's result when one was run.
/// A check of E episodes records E outcomes, so a window of E outcomes is
/// the last check, and successesInARow() >= K E means the last K checks all
/// succeeded. Throws std::invalid_argument when every < 1.
template <class Agent, class Check>
std::optional<EvalResult> settleOnGreedyCheck(SuccessSettling& settling, Agent& agent,
                                              std::uint64_t trial, std::int64_t every,
                                              Check&& check) {
  static_assert(std::is_invocable_r_v<EvalResult, Check&>,
                "settleOnGreedyCheck: check() must return an EvalResult");
  if (every < 1)
    throw std::invalid_argument("settleOnGreedyCheck: every must be >= 1 trial, got " +
                                std::to_string(every));
  if (trial == 0 || trial % std::uint64_t(every) != 0) return std::nullopt;
  EvalResult r = check();
  for (const bool ok : r.succeeded) settling.record(ok);
  agent.noise().setTrialScale(settling.scale());
  return r;
}

/// Greedy gating, one step: settleOnGreedyCheck with a check of one greedy
/// episode of agent on task (evaluateGreedy(agent, task, 1, seed)). Returns
/// the episode's success when one was run. Throws std::invalid_argument
/// when every < 1.
template <class Agent, Task T>
std::optional<bool> settleOnGreedyEpisode(SuccessSettling& settling, Agent& agent, T& task,
                                          std::uint64_t trial, std::int64_t every,
                                          std::uint64_t seed) {
  if (every < 1)
    throw std::invalid_argument("settleOnGreedyEpisode: every must be >= 1 trial, got " +
                                std::to_string(every));
  const std::optional<EvalResult> r = settleOnGreedyCheck(
      settling, agent, trial, every, [&] { return evaluateGreedy(agent, task, 1, seed); });
  if (!r) return std::nullopt;
  return r->successes == 1;
}

/// The train() trial callback of greedy gating: settleOnGreedyEpisode after
/// every trial (trial = stats.trial + 1), on the task being trained. With
/// stopWhenKept K > 0 it returns false, ending train() after that trial,
/// once K greedy episodes in a row succeeded (0: never; see the file comment).
/// Throws std::invalid_argument when every < 1 or stopWhenKept < 0.
/// @param settling, agent, task must outlive the callback.
template <class Agent, Task T>
[[nodiscard]] auto greedySettlingCallback(SuccessSettling& settling, Agent& agent, T& task,
                                          std::int64_t every, std::uint64_t seed,
                                          std::int64_t stopWhenKept = 0) {
  if (every < 1)
    throw std::invalid_argument("greedySettlingCallback: every must be >= 1 trial, got " +
                                std::to_string(every));
  if (stopWhenKept < 0)
    throw std::invalid_argument(
        "greedySettlingCallback: stopWhenKept must be >= 0 (0: never), "
        "got " +
        std::to_string(stopWhenKept));
  return [&settling, &agent, &task, every, seed, stopWhenKept](const TrialStats& stats) {
    (void)settleOnGreedyEpisode(settling, agent, task, stats.trial + 1, every, seed);
    return !settling.keptFor(stopWhenKept);
  };
}

}  // namespace aegsbfn
