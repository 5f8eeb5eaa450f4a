// aegsbfn/growth/ae_gsbfn.hpp - AE-GSBFN growth (Kanoh & Itoh): allocation
// plus elimination of units that keep the learner in one place
// (paper eqs. 11-13).
//
// Per network: tau, the time since the last elimination. Per unit (in the
// network's unit table): the activation trace xi_i and the age psi_i.
// Each control step, in this order:
//   1. xi_i <- eta xi_i + a_i(s(t)) for every unit                  (eq. 13)
//   2. of the units with xi_i > xi_max and psi_i > T_erase          (eq. 12)
//      the one with the largest xi (lowest index on ties) is removed, with
//      its weights and traces, and tau <- 0; at most one per step;
//   3. a unit is added at s(t) when eq. 10 holds and tau > T_add    (eq. 11)
//      (so no unit is re-allocated right after an elimination);
//   4. every psi_i and tau advance by one step dt.
// The control period dt is the learner's (ActorCriticParams::dt), handed to
// the policy when the learner builds it (core/policy_params.hpp).
// Time is counted in whole control steps; "tau > T_add" means more than
// floor(T_add/dt) steps have passed, which makes the rule exact for the
// paper's values (T_add = 1 s at dt = 0.01 s is 100 steps).
// Readings (docs/algorithm.md): tau starts at T_add + dt so the first
// allocations are not blocked; xi is reset at the start of each trial; psi
// and tau count learning time across trials.
//
// Thread safety: one policy per network; not shared.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/growth/allocation_criterion.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

class AeGsbfnGrowth {
 public:
  /// Defaults are the stand-up experiment's values (paper §4.1).
  struct Params {
    AllocationCriterion allocation{};  ///< delta_max = 0.5, a_min = 0.4
    double tAdd = 1.0;    ///< T_add, s: no allocation for this long after an elimination
    double eta = 0.9;     ///< eta: decay of the activation trace per step, in [0, 1)
    double xiMax = 5.0;   ///< xi_max: activation-trace threshold for elimination
    double tErase = 3.0;  ///< T_erase, s: minimum age of a unit before it may be eliminated
  };

  /// The policy's whole mutable state (for checkpoints).
  struct State {
    std::int64_t stepsSinceElimination = 0;  ///< tau in control steps
    GrowthCounters counters;
    friend bool operator==(const State&, const State&) = default;
  };

  /// @param params validated here; throws std::invalid_argument listing every problem.
  /// @param dt the learner's control period, s (> 0).
  AeGsbfnGrowth(Params params, double dt) : params_(params), dt_(dt) {
    ProblemList problems("AeGsbfnGrowth::Params");
    params_.allocation.validate(problems);
    problems.requireNonNegative("tAdd", params_.tAdd);
    if (!(params_.eta >= 0.0 && params_.eta < 1.0))
      problems.add("eta must be in [0, 1), got ", params_.eta);
    problems.requirePositive("xiMax", params_.xiMax);
    problems.requireNonNegative("tErase", params_.tErase);
    problems.requirePositive("dt", dt_);
    problems.throwIfAny();
    tAddSteps_ = wholeSteps(params_.tAdd);
    tEraseSteps_ = wholeSteps(params_.tErase);
    state_.stepsSinceElimination = tAddSteps_ + 1;
  }

  /// Resets every unit's activation trace xi (trial start).
  template <class Net>
  void beginTrial(Net& net) noexcept {
    net.activationTrace().setZero();
  }

  template <class Net, class Derived>
  GrowthEvent afterStep(Net& net, const Eigen::MatrixBase<Derived>& state,
                        const typename Net::Workspace& ws, typename Net::ScalarType h) {
    using Scalar = typename Net::ScalarType;
    AEGSBFN_ASSERT(ws.generation() == net.generation(), "AeGsbfnGrowth: stale workspace");
    GrowthEvent event;
    const Index n = net.units();
    auto xi = net.activationTrace();
    xi = Scalar(params_.eta) * xi + ws.activations();

    Index victim = -1;
    Scalar largest = Scalar(0);
    const auto age = net.unitAgeSteps();
    for (Index i = 0; i < n; ++i) {
      if (xi(i) > Scalar(params_.xiMax) && age(i) > tEraseSteps_ &&
          (victim < 0 || xi(i) > largest)) {
        victim = i;
        largest = xi(i);
      }
    }
    if (victim >= 0) {
      event.eliminated = true;
      event.eliminatedUnitId = net.unitId(victim);
      net.removeUnit(victim);
      state_.stepsSinceElimination = 0;
      ++state_.counters.eliminations;
    }

    if (state_.stepsSinceElimination > tAddSteps_ &&
        params_.allocation.wantsUnit(ws.units(), ws.maxLogActivation(), h))
      allocateUnit(net, state, event, state_.counters);

    net.unitAgeSteps().array() += 1;
    ++state_.stepsSinceElimination;
    return event;
  }

  [[nodiscard]] GrowthCounters counters() const noexcept { return state_.counters; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }
  /// The control period, s (the learner's).
  [[nodiscard]] double dt() const noexcept { return dt_; }
  [[nodiscard]] const State& state() const noexcept { return state_; }
  void restore(const State& s) {
    if (s.stepsSinceElimination < 0)
      throwInvalidArgument("AeGsbfnGrowth::restore", "stepsSinceElimination must be >= 0, got ",
                           s.stepsSinceElimination);
    state_ = s;
  }

  /// tau in seconds.
  [[nodiscard]] double timeSinceElimination() const noexcept {
    return double(state_.stepsSinceElimination) * dt_;
  }
  /// floor(T_add / dt): tau must exceed this many steps for an allocation.
  [[nodiscard]] std::int64_t allocationBlockSteps() const noexcept { return tAddSteps_; }
  /// floor(T_erase / dt): psi must exceed this many steps for an elimination.
  [[nodiscard]] std::int64_t eraseAgeSteps() const noexcept { return tEraseSteps_; }

 private:
  std::int64_t wholeSteps(double seconds) const {
    // The relative nudge absorbs the rounding of T/dt (1.0/0.01 = 99.999...).
    return static_cast<std::int64_t>(std::floor(seconds / dt_ * (1.0 + 1e-12)));
  }

  Params params_;
  double dt_;
  State state_;
  std::int64_t tAddSteps_ = 0;
  std::int64_t tEraseSteps_ = 0;
};

static_assert(GrowthPolicyFor<AeGsbfnGrowth, GaussianSoftmaxNetwork<8, 3>>);

}  // namespace aegsbfn
