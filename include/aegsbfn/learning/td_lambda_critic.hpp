// aegsbfn/learning/td_lambda_critic.hpp - the TD(lambda) critic over its own
// growing Gaussian softmax network (paper eqs. 2, 3, 5, 6).
//
//   V(s)     = sum_i v_i b_i(s)                                         (3)
//   delta(t) = r(t) + gamma V(s(t+1)) - V(s(t))                          (2)
//   v_i     <- v_i + beta delta(t) e_i                                   (5)
//   e_i     <- gamma lambda e_i + b_i(s(t))                              (6)
//
// Readings (docs/algorithm.md): V(s(t+1)) = 0 on a terminal (failure) step, a
// truncated (time-out) step still bootstraps; e = 0 at each trial start.
// The paper updates v (eq. 5) before the trace (eq. 6), so a step's own
// basis b(s(t)) only enters v from the next step on; that is the default.
// TraceUpdateOrder::BeforeValueUpdate gives the conventional accumulating
// trace (eq. 6 first, then eq. 5 with the new e).
//
// The critic holds two workspaces: the evaluation at s(t) ("current") and
// at s(t+1) ("next"). Each state is evaluated once: the next evaluation
// becomes the current one in advance(); after eq. 5 changes v only the
// output is recomputed (the basis is reused); after the growth policy adds
// or removes a unit the next workspace is re-evaluated.
// The eligibility traces e_i live in the network's unit table (column 0),
// so they follow their unit through additions and removals.
//
// Thread safety: not thread-safe; one critic per agent.
#pragma once

#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

/// Where eq. 6 (trace) sits relative to eq. 5 (value update) in a step.
enum class TraceUpdateOrder {
  AfterValueUpdate,   ///< the paper's order: eq. 5 with the old e, then eq. 6
  BeforeValueUpdate,  ///< conventional TD(lambda): eq. 6, then eq. 5 with the new e
};

[[nodiscard]] inline const char* toString(TraceUpdateOrder order) noexcept {
  return order == TraceUpdateOrder::AfterValueUpdate ? "after-value-update" : "before-value-update";
}

/// Critic hyper-parameters; defaults are the paper's (both experiments).
struct TdLambdaParams {
  double gamma = 0.9;   ///< discount per control step, in [0, 1]
  double beta = 0.02;   ///< critic learning rate, >= 0
  double lambda = 0.6;  ///< trace decay, in [0, 1]
  TraceUpdateOrder traceOrder = TraceUpdateOrder::AfterValueUpdate;

  void validate(ProblemList& problems) const {
    problems.requireInRange("gamma", gamma, 0.0, 1.0);
    problems.requireNonNegative("beta", beta);
    problems.requireInRange("lambda", lambda, 0.0, 1.0);
  }
};

/// @tparam StateDim state dimension (fixed > 0, or Dynamic).
/// @tparam Growth the critic network's growth policy (GrowthPolicyFor).
/// @tparam Scalar float or double.
template <int StateDim, class Growth, class Scalar = double>
class TdLambdaCritic {
 public:
  using Network = GaussianSoftmaxNetwork<StateDim, 1, Scalar>;
  using Workspace = typename Network::Workspace;
  using StateVector = typename Network::StateVector;
  using Params = TdLambdaParams;
  using GrowthPolicy = Growth;
  static_assert(GrowthPolicyFor<Growth, Network>,
                "TdLambdaCritic: Growth must satisfy GrowthPolicyFor<Growth, Network>");

  /// @param network the value network (may already hold units, e.g. a grid).
  /// @param growth its growth policy.
  /// @param params validated here; throws std::invalid_argument listing every problem.
  TdLambdaCritic(Network network, Growth growth, Params params = {})
      : network_(std::move(network)),
        growth_(std::move(growth)),
        params_(checked(params)),
        ws_{network_.makeWorkspace(), network_.makeWorkspace()},
        scratch_(network_.makeWorkspace()),
        state_(StateVector::Zero(network_.stateDim())),
        nextState_(StateVector::Zero(network_.stateDim())) {}

  // ------------------------------------------------------------ trial
  /// Trial start: e = 0, growth policy's beginTrial, V(s0) evaluated.
  /// @param s0 first state (stateDim() entries, finite; throws otherwise).
  template <class Derived>
  void beginTrial(const Eigen::MatrixBase<Derived>& s0) {
    network_.eligibility().setZero();
    growth_.beginTrial(network_);
    evaluate(s0);
  }

  /// (Re)evaluates the critic at s(t) = s into the current workspace.
  template <class Derived>
  void evaluate(const Eigen::MatrixBase<Derived>& s) {
    network_.evaluate(s, ws_[cur_]);
    state_ = s.template cast<Scalar>();
  }

  /// True when the current workspace was evaluated at s with the present units.
  template <class Derived>
  [[nodiscard]] bool isCurrent(const Eigen::MatrixBase<Derived>& s) const {
    return ws_[cur_].generation() == network_.generation() && s.size() == state_.size() &&
           (s.template cast<Scalar>().array() == state_.array()).all();
  }

  /// V(s(t)) from the current workspace (reflects every weight update so far).
  [[nodiscard]] Scalar value() const noexcept { return ws_[cur_].output()(0); }

  /// Evaluates V(s(t+1)) into the next workspace.
  /// @param next s(t+1), finite (throws otherwise).
  template <class Derived>
  Scalar evaluateNext(const Eigen::MatrixBase<Derived>& next) {
    network_.evaluate(next, ws_[1 - cur_]);
    nextState_ = next.template cast<Scalar>();
    hasNext_ = true;
    return nextValue();
  }

  /// Marks s(t+1) as terminal: no evaluation, V(s(t+1)) = 0.
  void setTerminalNext() noexcept { hasNext_ = false; }

  /// V(s(t+1)) as used by eq. 2: 0 after setTerminalNext().
  [[nodiscard]] Scalar nextValue() const noexcept {
    return hasNext_ ? ws_[1 - cur_].output()(0) : Scalar(0);
  }

  /// eq. 2 with the current V(s(t)) and nextValue().
  [[nodiscard]] Scalar tdError(Scalar reward) const noexcept {
    return reward + Scalar(params_.gamma) * nextValue() - value();
  }

  /// eqs. 5 and 6 in the configured order; refreshes V(s(t)) and V(s(t+1))
  /// from the new weights without re-evaluating the basis.
  /// @param delta a finite TD error.
  void update(Scalar delta) {
    AEGSBFN_ASSERT(std::isfinite(double(delta)), "TdLambdaCritic::update: non-finite delta");
    const Workspace& ws = ws_[cur_];
    AEGSBFN_ASSERT(ws.generation() == network_.generation(), "TdLambdaCritic: stale workspace");
    auto v = network_.weightMatrix().col(0);
    auto e = network_.eligibility().col(0);
    const Scalar rate = Scalar(params_.beta) * delta;
    const Scalar decay = Scalar(params_.gamma * params_.lambda);
    if (params_.traceOrder == TraceUpdateOrder::AfterValueUpdate) {
      v += rate * e;
      e = decay * e + ws.basis();
    } else {
      e = decay * e + ws.basis();
      v += rate * e;
    }
    network_.recomputeOutput(ws_[cur_]);
    if (hasNext_) network_.recomputeOutput(ws_[1 - cur_]);
  }

  /// Runs the growth policy at s(t) with h = delta; if it changed the unit
  /// set, V(s(t+1)) is re-evaluated (the current workspace is then stale).
  GrowthEvent grow(Scalar delta) {
    const GrowthEvent event = growth_.afterStep(network_, state_, ws_[cur_], delta);
    if (hasNext_ && ws_[1 - cur_].generation() != network_.generation())
      network_.evaluate(nextState_, ws_[1 - cur_]);
    return event;
  }

  /// s(t+1) becomes s(t) (no evaluation). Requires evaluateNext() before.
  void advance() noexcept {
    AEGSBFN_ASSERT(hasNext_, "TdLambdaCritic::advance: no next state evaluated");
    cur_ = 1 - cur_;
    std::swap(state_, nextState_);
    hasNext_ = false;
  }

  /// V(s) at any state, in a scratch workspace (leaves the trial untouched).
  template <class Derived>
  [[nodiscard]] Scalar valueAt(const Eigen::MatrixBase<Derived>& s) {
    network_.evaluate(s, scratch_);
    return scratch_.output()(0);
  }

  // ------------------------------------------------------------ access
  [[nodiscard]] Network& network() noexcept { return network_; }
  [[nodiscard]] const Network& network() const noexcept { return network_; }
  [[nodiscard]] Growth& growth() noexcept { return growth_; }
  [[nodiscard]] const Growth& growth() const noexcept { return growth_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }
  /// s(t) (trial-local).
  [[nodiscard]] const StateVector& state() const noexcept { return state_; }
  /// The evaluation at s(t) (trial-local).
  [[nodiscard]] const Workspace& currentWorkspace() const noexcept { return ws_[cur_]; }
  /// The evaluation at s(t+1) (trial-local; valid after evaluateNext()).
  [[nodiscard]] const Workspace& nextWorkspace() const noexcept { return ws_[1 - cur_]; }

 private:
  static Params checked(const Params& p) {
    ProblemList problems("TdLambdaCritic::Params");
    p.validate(problems);
    problems.throwIfAny();
    return p;
  }

  Network network_;
  Growth growth_;
  Params params_;
  Workspace ws_[2];
  Workspace scratch_;
  StateVector state_;
  StateVector nextState_;
  int cur_ = 0;
  bool hasNext_ = false;
};

}  // namespace aegsbfn
