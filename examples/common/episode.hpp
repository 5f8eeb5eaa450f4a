// examples/common/episode.hpp - one episode outside learning, the way the
// learning programs' --replay (a checkpoint's greedy policy), --inspect and
// the stamping's baselines (--policy scripted / hold) run it: from the
// task's evaluation start, no learning, the task left at the episode's end
// so that the program reports its outcome, statistics and recording.
//
// Thread safety: runs on the calling thread; the task must not be used
// elsewhere meanwhile.
#pragma once

#include <cstdint>
#include <iostream>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/learning/evaluate.hpp"
#include "aegsbfn/learning/task.hpp"

namespace aegsbfn::examples {

/// What runEpisode saw.
template <class State>
struct Episode {
  double totalReturn = 0.0;   ///< sum of the rewards
  std::vector<State> states;  ///< s(0) .. s(T-1): the states the policy acted in
};

/// Runs one episode of `policy` (a callable taking the state, returning an
/// action convertible to T::Action) on `task` from
/// task.reset(RandomStream(seed, kEvalStream)), until the task ends it.
template <Task T, class Policy>
Episode<typename T::State> runEpisode(T& task, std::uint64_t seed, Policy&& policy) {
  RandomStream rng(seed, kEvalStream);
  Episode<typename T::State> e;
  e.states.push_back(task.reset(rng));
  for (;;) {
    const auto tr = task.step(typename T::Action(policy(e.states.back())));
    e.totalReturn += tr.reward;
    if (tr.terminal || tr.truncated) break;
    e.states.push_back(tr.next);
  }
  return e;
}

/// --visualize: opens the plant's Simbody visualizer, or says on stderr why
/// it cannot and that the episode runs headless.
template <class Plant>
void openVisualizerOrSay(Plant& plant, const char* program) {
  if (!plant.enableVisualizer())
    std::cerr << program << ": visualizer unavailable (" << plant.visualizerFailure()
              << "); running headless\n";
}

}  // namespace aegsbfn::examples
