// aegsbfn/growth/a_gsbfn.hpp - A-GSBFN growth (Morimoto & Doya): units are
// allocated, never eliminated (paper eq. 10).
//
// Each step: if the network is empty, or |h(t)| > delta_max and
// max_i a_i(s(t)) < a_min, a unit with zero weights is added at s(t). When the
// network is at its unit cap the allocation is refused and counted.
//
// Thread safety: one policy per network; not shared.
#pragma once

#include <Eigen/Core>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/growth/allocation_criterion.hpp"
#include "aegsbfn/growth/growth_policy.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace aegsbfn {

class AGsbfnGrowth {
 public:
  struct Params {
    AllocationCriterion allocation{};  ///< delta_max = 0.5, a_min = 0.4 (stand-up)
  };

  /// The policy's whole mutable state (for checkpoints).
  struct State {
    GrowthCounters counters;
    friend bool operator==(const State&, const State&) = default;
  };

  AGsbfnGrowth() : AGsbfnGrowth(Params{}) {}
  explicit AGsbfnGrowth(Params params) : params_(params) {
    ProblemList problems("AGsbfnGrowth::Params");
    params_.allocation.validate(problems);
    problems.throwIfAny();
  }

  template <class Net>
  void beginTrial(Net& /*net*/) noexcept {}

  template <class Net, class Derived>
  GrowthEvent afterStep(Net& net, const Eigen::MatrixBase<Derived>& state,
                        const typename Net::Workspace& ws, typename Net::ScalarType h) {
    AEGSBFN_ASSERT(ws.generation() == net.generation(), "AGsbfnGrowth: stale workspace");
    GrowthEvent event;
    if (!params_.allocation.wantsUnit(ws.units(), ws.maxLogActivation(), h)) return event;
    allocateUnit(net, state, event, state_.counters);
    return event;
  }

  [[nodiscard]] GrowthCounters counters() const noexcept { return state_.counters; }
  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] const State& state() const noexcept { return state_; }
  void restore(const State& s) noexcept { state_ = s; }

 private:
  Params params_;
  State state_;
};

static_assert(GrowthPolicyFor<AGsbfnGrowth, GaussianSoftmaxNetwork<8, 3>>);

}  // namespace aegsbfn
