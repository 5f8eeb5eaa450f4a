// learning_test_support.hpp - small user-written policies and tasks shared by
// the learning tests: they double as proof that user types satisfy the
// NoisePolicy, GrowthPolicyFor and Task concepts.
#pragma once

#include <cmath>
#include <cstring>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/learning/noise_policy.hpp"
#include "aegsbfn/learning/task.hpp"

namespace aegsbfn::test {

/// Noise that replays given vectors (then zeros), for hand-computed steps.
class ScriptedNoise {
 public:
  struct Params {
    std::vector<std::vector<double>> script;  ///< n(t) of the first steps
  };
  struct State {};
  explicit ScriptedNoise(Params p = {}) : script_(p.script.begin(), p.script.end()) {}
  void beginTrial(Index) {}
  template <class Derived>
  void sample(RandomStream&, double value, Eigen::MatrixBase<Derived>& out) {
    lastValue = value;
    out.setZero();
    if (script_.empty()) return;
    for (Index j = 0; j < out.size(); ++j) out(j) = typename Derived::Scalar(script_.front()[j]);
    script_.pop_front();
  }
  [[nodiscard]] State state() const { return {}; }
  void restore(const State&) {}
  double lastValue = 0.0;

 private:
  std::deque<std::vector<double>> script_;
};
static_assert(NoisePolicy<ScriptedNoise, Vector<float, 2>>);

/// A growth policy that changes nothing and records what it was shown.
struct RecordingGrowth {
  template <class Net>
  void beginTrial(Net&) {
    ++trialsBegun;
  }
  template <class Net, class Derived>
  GrowthEvent afterStep(Net& net, const Eigen::MatrixBase<Derived>& state,
                        const typename Net::Workspace& ws, typename Net::ScalarType h) {
    hs.push_back(double(h));
    stateSeen = state.template cast<double>();
    staleWorkspace = staleWorkspace || ws.generation() != net.generation();
    return {};
  }
  [[nodiscard]] GrowthCounters counters() const { return {}; }
  std::vector<double> hs;
  VectorX<double> stateSeen;
  bool staleWorkspace = false;
  int trialsBegun = 0;
};

/// A point mass on a line between two walls: s = (x, v), force u, dt 0.05 s,
/// reward -x^2, 200 steps. A wall at |x| = 2 stops the point (v = 0), so a
/// trial cannot be ended early to escape the cost. Zero force keeps x fixed,
/// so a learner must push towards 0 and brake to do well.
struct WallTask {
  using State = Vector<double, 2>;
  using Action = Vector<double, 1>;
  State reset(RandomStream& rng) {
    steps_ = 0;
    s_ = State(rng.uniform(-1.0, 1.0), 0.0);
    return s_;
  }
  Transition<State> step(const Action& a) {
    constexpr double dt = 0.05;
    s_(1) += dt * a(0);
    s_(0) += dt * s_(1);
    if (std::abs(s_(0)) > 2.0) {
      s_(0) = std::copysign(2.0, s_(0));
      s_(1) = 0.0;
    }
    ++steps_;
    Transition<State> t;
    t.next = s_;
    t.reward = -s_(0) * s_(0);
    t.truncated = steps_ >= 200;
    return t;
  }

 private:
  State s_ = State::Zero();
  int steps_ = 0;
};
static_assert(Task<WallTask>);

/// Bitwise equality of two Eigen objects (sizes and every byte).
template <class A, class B>
bool bitIdentical(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  using Scalar = typename A::Scalar;
  const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> pa = a, pb = b;
  return pa.rows() == pb.rows() && pa.cols() == pb.cols() &&
         std::memcmp(pa.data(), pb.data(), sizeof(Scalar) * std::size_t(pa.size())) == 0;
}

}  // namespace aegsbfn::test
