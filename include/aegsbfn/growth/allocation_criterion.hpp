// aegsbfn/growth/allocation_criterion.hpp - the allocation test shared by
// A-GSBFN and AE-GSBFN (paper eq. 10):
//   allocate a unit at s(t) when |h(t)| > delta_max and max_i a_i(s(t)) < a_min.
// The activation test is done in the log domain, max_i log a_i < log a_min,
// so an underflowing a_i (log a ~ -800) can never cause a spurious decision.
// An empty network always wants its first unit (unless h is non-finite).
#pragma once

#include <cmath>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

struct AllocationCriterion {
  double deltaMax = 0.5;  ///< delta_max: TD-signal threshold (stand-up value)
  double aMin = 0.4;      ///< a_min: activation threshold in (0, 1) (stand-up value)

  void validate(ProblemList& problems) const {
    problems.requireNonNegative("deltaMax", deltaMax);
    if (!(aMin > 0.0 && aMin < 1.0)) problems.add("aMin must be in (0, 1), got ", aMin);
  }

  /// @param units number of units in the network.
  /// @param maxLogActivation max_i log a_i(s(t)) from the workspace.
  /// @param h the TD signal of the step. A non-finite h (NaN or Inf) never
  ///        allocates, not even the first unit: such a step is skipped by the
  ///        learner (docs/learning.md) and must not change the network either.
  template <class Scalar>
  [[nodiscard]] bool wantsUnit(Index units, Scalar maxLogActivation, Scalar h) const noexcept {
    if (!std::isfinite(double(h))) return false;
    if (units == 0) return true;
    return std::abs(double(h)) > deltaMax && double(maxLogActivation) < std::log(aMin);
  }
};

}  // namespace aegsbfn
