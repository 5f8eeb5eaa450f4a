// aegsbfn/learning/task.hpp - the Task concept: what the learner interacts with.
//
// A task is an episodic environment with a continuous state and action:
//   reset(rng)  -> first state of a new trial (the task draws any randomness
//                  of its start from the stream it is given);
//   step(a)     -> Transition: next state, reward r(t), and whether the trial
//                  ended by failure (terminal: V(s(t+1)) = 0 in the TD error)
//                  or by a limit (truncated: the last step still bootstraps).
// Optional hooks, used when present:
//   bool success() const     - did the trial that just ended succeed;
//   std::string name() const - a short id for logs ("Pendulum-v1");
//   bool setEvaluation(bool on) - greedy evaluation episodes follow (on) or
//                  learning trials (off); returns the previous setting. For a
//                  task whose learning trials start elsewhere than where its
//                  controller is judged (drawn learning starts, a nominal
//                  evaluation start); evaluateGreedy turns it on for its
//                  episodes.
//
// HOAP-1 tasks, the classic control tasks and users' own tasks satisfy it;
// MinimalTask below is the type to copy when writing one.
#pragma once

#include <concepts>
#include <string>

#include <Eigen/Core>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// The outcome of one control step.
/// @tparam StateT the task's state vector type.
template <class StateT>
struct Transition {
  StateT next;             ///< s(t+1)
  double reward = 0.0;     ///< r(t)
  bool terminal = false;   ///< the trial failed (fell): no bootstrap from s(t+1)
  bool truncated = false;  ///< the trial hit a limit: bootstrap from s(t+1)
};

/// The transition of a step that refused its action (one holding a NaN or
/// an infinity, which must not reach a plant): the state unchanged, the
/// task's failure `reward`, terminal.
template <class StateT>
[[nodiscard]] Transition<StateT> refusedActionTransition(const StateT& state, double reward) {
  Transition<StateT> tr;
  tr.next = state;
  tr.reward = reward;
  tr.terminal = true;
  return tr;
}

template <class T>
concept Task = requires(T& task, RandomStream& rng, const typename T::Action& action) {
  typename T::State;
  typename T::Action;
  requires std::derived_from<typename T::State, Eigen::MatrixBase<typename T::State>>;
  requires std::derived_from<typename T::Action, Eigen::MatrixBase<typename T::Action>>;
  { task.reset(rng) } -> std::convertible_to<typename T::State>;
  { task.step(action) } -> std::convertible_to<Transition<typename T::State>>;
};

/// A task with the optional evaluation switch (see the file comment):
/// `setEvaluation(on)` selects the starts of greedy evaluation episodes (on)
/// or of learning trials (off) and returns the previous setting.
template <class T>
concept HasEvaluationStarts = requires(T& task) {
  { task.setEvaluation(true) } -> std::convertible_to<bool>;
};

/// A conforming task to copy: a point on a line that should reach x = 0.
/// State (x, v) in m and m/s, action a force in N; reward -x^2; fails when
/// |x| > 2 m; truncated after 200 steps of 0.05 s.
struct MinimalTask {
  using State = Vector<double, 2>;
  using Action = Vector<double, 1>;

  State reset(RandomStream& rng) {
    steps_ = 0;
    state_ = State(rng.uniform(-1.0, 1.0), 0.0);
    return state_;
  }

  Transition<State> step(const Action& a) {
    constexpr double dt = 0.05;
    state_(1) += dt * a(0);
    state_(0) += dt * state_(1);
    ++steps_;
    Transition<State> t;
    t.next = state_;
    t.reward = -state_(0) * state_(0);
    t.terminal = std::abs(state_(0)) > 2.0;
    t.truncated = !t.terminal && steps_ >= 200;
    return t;
  }

  [[nodiscard]] bool success() const { return std::abs(state_(0)) < 0.05; }
  [[nodiscard]] std::string name() const { return "MinimalTask"; }

 private:
  State state_ = State::Zero();
  int steps_ = 0;
};

static_assert(Task<MinimalTask>, "MinimalTask must satisfy the Task concept");

}  // namespace aegsbfn
