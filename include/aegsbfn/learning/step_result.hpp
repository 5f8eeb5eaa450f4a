// aegsbfn/learning/step_result.hpp - what one learning step did: the TD error
// of paper eq. 2, the values it came from, whether the update was skipped,
// and what each network's growth policy did (eqs. 10-13).
#pragma once

#include "aegsbfn/growth/growth_policy.hpp"

namespace aegsbfn {

/// @tparam Scalar the agent's scalar type.
template <class Scalar>
struct StepResult {
  Scalar delta = Scalar(0);      ///< delta(t), eq. 2 (NaN or Inf when skipped for it)
  Scalar value = Scalar(0);      ///< V(s(t)) before the update
  Scalar nextValue = Scalar(0);  ///< V(s(t+1)) before the update (0 on a terminal step)
  /// The update was skipped (non-finite reward, next state or TD error): all
  /// weights are bit-identical to before and no growth policy ran.
  bool skipped = false;
  GrowthEvent actorGrowth;   ///< the actor network's growth event
  GrowthEvent criticGrowth;  ///< the critic network's growth event
  bool trialEnded = false;   ///< the step was terminal or truncated
};

}  // namespace aegsbfn
