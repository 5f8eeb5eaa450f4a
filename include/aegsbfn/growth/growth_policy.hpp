// aegsbfn/growth/growth_policy.hpp - the GrowthPolicy concept: who decides,
// after each control step, whether a network gains or loses units.
//
// A growth policy sees, once per step and after the learning updates, the
// network, the state s(t), the workspace evaluated at s(t) and the step's
// TD signal h(t) (h = delta at the critic, max_j |delta n_j| at the actor;
// paper eq. 10). It may add units (at s(t)) and remove units; its per-unit
// bookkeeping lives in the network's unit table (activation trace, age), so
// removing a unit can never leave the policy's data inconsistent.
//
// Policies: NoGrowth (fixed units, e.g. a grid; copy it to write your own),
// AGsbfnGrowth (allocation, eq. 10), AeGsbfnGrowth (allocation and
// elimination, eqs. 11-13).
#pragma once

#include <concepts>
#include <cstdint>

#include <Eigen/Core>

#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// What a policy did in one step.
struct GrowthEvent {
  bool allocated = false;   ///< a unit was added (at index allocatedUnit)
  bool eliminated = false;  ///< a unit was removed
  bool refused = false;     ///< an allocation was wanted but the network is full
  Index allocatedUnit = -1;
  std::uint64_t eliminatedUnitId = 0;
};

/// Cumulative counts of a policy's events.
struct GrowthCounters {
  std::uint64_t allocations = 0;
  std::uint64_t eliminations = 0;
  std::uint64_t refusals = 0;
  friend bool operator==(const GrowthCounters&, const GrowthCounters&) = default;
};

/// Adds a unit at `state` and records the outcome in `event` and `counters`:
/// an allocation, or a refusal when the network is at its unit cap. Shared by
/// the allocating policies so that every refusal is counted the same way.
template <class Net, class Derived>
void allocateUnit(Net& net, const Eigen::MatrixBase<Derived>& state, GrowthEvent& event,
                  GrowthCounters& counters) {
  if (const auto index = net.addUnit(state)) {
    event.allocated = true;
    event.allocatedUnit = *index;
    ++counters.allocations;
  } else {
    event.refused = true;
    ++counters.refusals;
  }
}

/// P is a growth policy for network type Net.
template <class P, class Net>
concept GrowthPolicyFor = requires(P& policy, const P& cpolicy, Net& net,
                                   const typename Net::StateVector& state,
                                   const typename Net::Workspace& ws, typename Net::ScalarType h) {
  /// Called at the start of each trial (AE-GSBFN resets the activation traces).
  { policy.beginTrial(net) } -> std::same_as<void>;
  /// Called once per control step, after the learning updates.
  { policy.afterStep(net, state, ws, h) } -> std::same_as<GrowthEvent>;
  { cpolicy.counters() } -> std::convertible_to<GrowthCounters>;
};

}  // namespace aegsbfn
