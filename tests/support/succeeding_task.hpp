// tests/support/succeeding_task.hpp - a Task whose every trial succeeds: one
// step from a fixed state, truncated, success() true. For tests of what
// counts successes (the success settling, its greedy checks, the stop rule).
#pragma once

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/task.hpp"

namespace aegsbfn::test {

struct AlwaysSucceeds {
  using State = Vector<double, 2>;
  using Action = Vector<double, 1>;
  State reset(RandomStream&) { return State(0.5, 0.0); }
  Transition<State> step(const Action&) {
    Transition<State> t;
    t.next = State(0.5, 0.0);
    t.reward = 0.0;
    t.truncated = true;
    return t;
  }
  [[nodiscard]] bool success() const { return true; }
};
static_assert(Task<AlwaysSucceeds>);

}  // namespace aegsbfn::test
