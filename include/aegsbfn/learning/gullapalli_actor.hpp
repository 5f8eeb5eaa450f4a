// aegsbfn/learning/gullapalli_actor.hpp - the Gullapalli (1990) stochastic
// real-valued actor over its own growing Gaussian softmax network
// (paper eqs. 1 and 4).
//
//   u_j(t) = u_max_j * g( sum_i w_ij b_i(s(t)) + n_j(t) )              (1)
//   g(x)   = 2 / (1 + exp(-x)) - 1   ( = tanh(x/2), onto (-1, 1) )
//   w_ij  <- w_ij + alpha delta(t) n_j(t) b_i(s(t))                    (4)
//
// Opt-in (lambda > 0; default 0 is eq. 4 as above): an eligibility trace per
// unit and output (Doya 2000, continuous actor-critic) that decays by
// gamma * lambda per step (gamma: the learner's discount, handed to the actor
// when it is built), kept in the network's unit table (eligibility(),
// N x ActionDim; zeroed at beginTrial):
//   e_ij  <- gamma lambda e_ij + n_j(t) b_i(s(t))
//   w_ij  <- w_ij + alpha delta(t) e_ij
// so a TD error is also credited to the noise of earlier steps.
//
// Opt-in (weightBound B > 0; default 0: no bound): after each update every
// w_ij is clipped to [-B, B]. The b_i are positive and sum to 1, so the
// pre-squash sum_i w_ij b_i then stays within [-B, B] everywhere, and the
// greedy action within u_max g(B), and g' >= g'(B): a small B keeps the
// output out of the squash's flat tails, where g' ~ 0 and the noise can no
// longer change the action (eq. 4 then has no signal with which to undo a
// weight that drove it there).
//
// The noise n(t) is given by the caller (the agent draws it from its
// NoisePolicy); the update correlates it with the TD error: noise that led
// to a better-than-expected outcome is built into the weights. The growth
// policy sees h(t) = max_j |delta(t) n_j(t)| (the reading of eq. 10 for
// several action dimensions, docs/algorithm.md).
//
// Thread safety: not thread-safe; one actor per agent.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

/// Actor hyper-parameters; defaults are the stand-up experiment's (§4.1).
struct GullapalliParams {
  double alpha = 0.1;  ///< actor learning rate, >= 0
  /// u_max_j, the action bound per dimension (action units, e.g. rad per
  /// step): one entry applies to every dimension, else one per dimension.
  std::vector<double> uMax{3.14159265358979323846 / 36.0};
  /// Opt-in actor eligibility trace (not in the paper), in [0, 1]: the trace
  /// decays by gamma * lambda per step; 0 (default): no trace, eq. 4 as the
  /// paper has it.
  double lambda = 0.0;
  /// Opt-in bound on the actor's weights (not in the paper), >= 0 and
  /// finite: each update clips every w_ij to [-weightBound, weightBound],
  /// which bounds the pre-squash output sum_i w_ij b_i by the same value;
  /// 0 (default): no bound, eq. 4 as the paper has it.
  double weightBound = 0.0;

  /// @param actionDim the actor's number of outputs.
  /// @param gamma the learner's discount (the trace decays by gamma * lambda < 1).
  void validate(ProblemList& problems, Index actionDim, double gamma) const {
    if (!(lambda >= 0.0 && lambda <= 1.0))
      problems.add("actor lambda must be in [0, 1], got ", lambda);
    else if (lambda > 0.0 && !(gamma * lambda < 1.0))
      problems.add("the actor trace decay gamma * lambda must be < 1, got ", gamma * lambda);
    problems.requireNonNegative("alpha", alpha);
    if (!(std::isfinite(weightBound) && weightBound >= 0.0))
      problems.add("actor weightBound must be finite and >= 0 (0: no bound), got ", weightBound);
    if (uMax.size() != 1 && Index(uMax.size()) != actionDim)
      problems.add("uMax must have 1 or ", actionDim, " (action dimension) entries, got ",
                   uMax.size());
    for (std::size_t j = 0; j < uMax.size(); ++j)
      if (!(std::isfinite(uMax[j]) && uMax[j] > 0.0))
        problems.add("uMax[", j, "] must be finite and > 0, got ", uMax[j]);
  }
};

/// @tparam StateDim state dimension (fixed > 0, or Dynamic).
/// @tparam ActionDim action dimension (fixed > 0, or Dynamic).
/// @tparam Growth the actor network's growth policy (GrowthPolicyFor).
/// @tparam Scalar float or double.
template <int StateDim, int ActionDim, class Growth, class Scalar = double>
class GullapalliActor {
 public:
  using Network = GaussianSoftmaxNetwork<StateDim, ActionDim, Scalar>;
  using Workspace = typename Network::Workspace;
  using StateVector = typename Network::StateVector;
  using ActionVector = typename Network::OutputVector;
  using Params = GullapalliParams;
  using GrowthPolicy = Growth;
  static_assert(GrowthPolicyFor<Growth, Network>,
                "GullapalliActor: Growth must satisfy GrowthPolicyFor<Growth, Network>");

  /// @param network the policy network (may already hold units).
  /// @param growth its growth policy.
  /// @param params validated here; throws std::invalid_argument listing every problem.
  /// @param gamma the learner's discount per step, for the trace decay gamma * lambda.
  GullapalliActor(Network network, Growth growth, Params params, double gamma)
      : network_(std::move(network)),
        growth_(std::move(growth)),
        params_(checked(params, network_.outDim(), gamma)),
        traceDecay_(gamma * params_.lambda),
        ws_(network_.makeWorkspace()),
        scratch_(network_.makeWorkspace()),
        state_(StateVector::Zero(network_.stateDim())),
        uMax_(ActionVector::Zero(network_.outDim())),
        noise_(ActionVector::Zero(network_.outDim())),
        action_(ActionVector::Zero(network_.outDim())) {
    for (Index j = 0; j < uMax_.size(); ++j)
      uMax_(j) = Scalar(params_.uMax.size() == 1 ? params_.uMax[0] : params_.uMax[j]);
  }

  /// g(x) = 2 / (1 + exp(-x)) - 1, computed as tanh(x/2).
  [[nodiscard]] static Scalar squash(Scalar x) noexcept { return std::tanh(x / Scalar(2)); }

  /// Trial start: the growth policy's beginTrial; with a trace, e = 0.
  void beginTrial() {
    if (traceDecay_ > 0.0) network_.eligibility().setZero();
    growth_.beginTrial(network_);
  }

  /// Sets GullapalliParams::lambda (the trace decays by gamma * lambda); call
  /// between trials. Throws std::invalid_argument outside [0, 1] or if
  /// gamma * lambda = 1; nothing changes then.
  /// @param gamma the learner's discount per step.
  void setLambda(double lambda, double gamma) {
    Params p = params_;
    p.lambda = lambda;
    params_ = checked(p, network_.outDim(), gamma);
    traceDecay_ = gamma * params_.lambda;
  }

  /// eq. 1: evaluates the network at s(t) and returns u(t) for noise n(t).
  /// The evaluation and n are kept for update() and grow().
  /// @param s s(t), finite (throws otherwise).
  /// @param noise n(t), actionDim() entries (pre-squash units).
  template <class DerivedS, class DerivedN>
  const ActionVector& act(const Eigen::MatrixBase<DerivedS>& s,
                          const Eigen::MatrixBase<DerivedN>& noise) {
    network_.evaluate(s, ws_);
    state_ = s.template cast<Scalar>();
    noise_ = noise.template cast<Scalar>();
    squashInto(ws_.output() + noise_, action_);
    return action_;
  }

  /// u = u_max g(W^T b(s)) with n = 0, in a scratch workspace (the trial's
  /// evaluation is left untouched).
  template <class Derived>
  [[nodiscard]] ActionVector greedyAction(const Eigen::MatrixBase<Derived>& s) {
    network_.evaluate(s, scratch_);
    ActionVector u(action_.size());
    squashInto(scratch_.output(), u);
    return u;
  }

  /// eq. 4 with the basis and noise of the last act() (with a trace: the
  /// trace gets n b first, then w += alpha delta e); with a weight bound B,
  /// then w <- clip(w, -B, B).
  /// @param delta a finite TD error.
  void update(Scalar delta) {
    AEGSBFN_ASSERT(std::isfinite(double(delta)), "GullapalliActor::update: non-finite delta");
    AEGSBFN_ASSERT(ws_.generation() == network_.generation(), "GullapalliActor: stale workspace");
    auto w = network_.weightMatrix();
    const Scalar rate = Scalar(params_.alpha) * delta;
    if (traceDecay_ > 0.0) {
      auto e = network_.eligibility();
      const Scalar decay = Scalar(traceDecay_);
      for (Index j = 0; j < w.cols(); ++j) {
        e.col(j) = decay * e.col(j) + noise_(j) * ws_.basis();
        w.col(j) += rate * e.col(j);
      }
    } else {
      for (Index j = 0; j < w.cols(); ++j) w.col(j) += (rate * noise_(j)) * ws_.basis();
    }
    if (params_.weightBound > 0.0) {
      const Scalar bound = Scalar(params_.weightBound);
      w = w.cwiseMax(-bound).cwiseMin(bound);
    }
  }

  /// h(t) = max_j |delta n_j(t)|.
  [[nodiscard]] Scalar growthSignal(Scalar delta) const noexcept {
    Scalar h = Scalar(0);
    for (Index j = 0; j < noise_.size(); ++j) h = std::max(h, std::abs(delta * noise_(j)));
    return h;
  }

  /// Runs the growth policy at s(t) with h = growthSignal(delta).
  GrowthEvent grow(Scalar delta) {
    return growth_.afterStep(network_, state_, ws_, growthSignal(delta));
  }

  // ------------------------------------------------------------ access
  [[nodiscard]] Index actionDim() const noexcept { return network_.outDim(); }
  [[nodiscard]] Network& network() noexcept { return network_; }
  [[nodiscard]] const Network& network() const noexcept { return network_; }
  [[nodiscard]] Growth& growth() noexcept { return growth_; }
  [[nodiscard]] const Growth& growth() const noexcept { return growth_; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }
  /// The trace's decay per step, gamma * lambda (0: no trace).
  [[nodiscard]] double traceDecay() const noexcept { return traceDecay_; }
  /// u_max per dimension.
  [[nodiscard]] const ActionVector& uMax() const noexcept { return uMax_; }
  /// n(t), u(t), s(t) and the evaluation of the last act() (trial-local).
  [[nodiscard]] const ActionVector& noise() const noexcept { return noise_; }
  [[nodiscard]] const ActionVector& action() const noexcept { return action_; }
  [[nodiscard]] const StateVector& state() const noexcept { return state_; }
  [[nodiscard]] const Workspace& workspace() const noexcept { return ws_; }

 private:
  /// out_j = u_max_j g(x_j) (eq. 1 after the pre-squash sum).
  template <class Derived>
  void squashInto(const Eigen::MatrixBase<Derived>& x, ActionVector& out) const {
    for (Index j = 0; j < out.size(); ++j) out(j) = uMax_(j) * squash(x(j));
  }

  static Params checked(const Params& p, Index actionDim, double gamma) {
    ProblemList problems("GullapalliActor::Params");
    p.validate(problems, actionDim, gamma);
    problems.throwIfAny();
    return p;
  }

  Network network_;
  Growth growth_;
  Params params_;
  double traceDecay_;
  Workspace ws_;
  Workspace scratch_;
  StateVector state_;
  ActionVector uMax_;
  ActionVector noise_;
  ActionVector action_;
};

}  // namespace aegsbfn
