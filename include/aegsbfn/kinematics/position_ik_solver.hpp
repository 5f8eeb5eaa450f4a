// aegsbfn/kinematics/position_ik_solver.hpp - iterative inverse kinematics of
// a chain's tip position with the singularity-robust inverse, eqs. (17)-(19).
//
// Eq. (17) resolves a coordinate change dP into a joint change,
// dtheta = J(theta)^-1 dP; eq. (18) replaces J^-1 where J is not square or
// near-singular. Each iteration here computes the position error
// e = p* - p_tip(q), takes dP = e (shortened to at most maxTaskStep), the
// joint step dtheta = J^T (J J^T + k_s I)^-1 dP of eq. (18) with the damping
// of eq. (19), shortens it to at most maxJointStep per joint, and updates
// q <- clamp(q + dtheta).
// A joint resting on a limit whose step points outward is taken out of that
// iteration (its Jacobian column is zeroed and the step recomputed), so the
// other joints take over its share.
//
// Non-convergence is a result, never an exception: the solver says whether it
// converged and why it stopped. Only bad input (wrong sizes, NaN) throws.
//
// Thread safety: solve() is const; give each thread its own workspace.
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "aegsbfn/kinematics/singularity_robust_inverse.hpp"

namespace aegsbfn {

/// Why PositionIkSolver::solve() stopped.
enum class IkStopReason {
  Converged,       ///< |p* - p_tip| <= tolerance
  IterationLimit,  ///< maxIterations steps taken without converging
  Stalled,     ///< no progress for stallIterations steps (target blocked by limits or out of reach)
  Unreachable  ///< p* lies farther from joint 1 than the chain's reach; no step taken
};

/// A short name for logs: "Converged", "IterationLimit", "Stalled", "Unreachable".
[[nodiscard]] constexpr std::string_view toString(IkStopReason r) noexcept {
  switch (r) {
    case IkStopReason::Converged:
      return "Converged";
    case IkStopReason::IterationLimit:
      return "IterationLimit";
    case IkStopReason::Stalled:
      return "Stalled";
    case IkStopReason::Unreachable:
      return "Unreachable";
  }
  return "?";
}

/// Parameters of the iterative position solver.
struct PositionIkParams {
  int maxIterations = 500;    ///< cap on steps per solve
  double tolerance = 1e-5;    ///< m, convergence threshold on |p* - p_tip|
  double maxTaskStep = 0.02;  ///< m, cap on |dP| per step
  double maxJointStep = 0.2;  ///< rad, cap on each |dtheta_i| per step
  int stallIterations = 10;   ///< steps without progress before giving up
  /// Extra attempts from spread-out starting angles when a solve stalls or
  /// hits the iteration cap (a local method can end in a joint-limit corner
  /// although the target is reachable); the best attempt is returned.
  int restarts = 8;
  double stallImprovement =
      1e-9;  ///< m, a decrease of the residual smaller than this is no progress
  SingularityRobustParams inverse;  ///< k0, w0 of eq. (19)

  /// Throws std::invalid_argument listing every bad field.
  void validate() const {
    ProblemList problems("PositionIkParams");
    if (maxIterations < 1) problems.add("maxIterations must be >= 1, got ", maxIterations);
    problems.requirePositive("tolerance", tolerance);
    problems.requirePositive("maxTaskStep", maxTaskStep);
    problems.requirePositive("maxJointStep", maxJointStep);
    if (stallIterations < 1) problems.add("stallIterations must be >= 1, got ", stallIterations);
    if (restarts < 0) problems.add("restarts must be >= 0, got ", restarts);
    problems.requireNonNegative("stallImprovement", stallImprovement);
    problems.requireNonNegative("inverse.k0", inverse.k0);
    problems.requirePositive("inverse.w0", inverse.w0);
    problems.throwIfAny();
  }
};

/// The outcome of one solve.
/// @tparam Dofs, Scalar as the chain's.
template <int Dofs, class Scalar = double>
struct PositionIkResult {
  bool converged = false;
  IkStopReason reason = IkStopReason::IterationLimit;
  int iterations = 0;         ///< steps taken
  Scalar residual = 0;        ///< m, |p* - p_tip(q)| at the returned q
  Scalar manipulability = 0;  ///< w at the last step (or at q when no step was taken)
  Vector<Scalar, Dofs> q;     ///< rad, the final joint angles, always within the limits
};

/// Iterative tip-position inverse kinematics for a SerialChain.
/// @tparam Dofs joints of the chain (fixed or Dynamic). @tparam Scalar float or double.
template <int Dofs, class Scalar = double>
class PositionIkSolver {
 public:
  using Chain = SerialChain<Dofs, Scalar>;
  using Workspace = typename Chain::Workspace;
  using JointVector = typename Chain::JointVector;
  using Vector3 = typename Chain::Vector3;
  using Result = PositionIkResult<Dofs, Scalar>;
  using Inverse = SingularityRobustInverse<3, Dofs, Scalar>;

  /// @param chain the chain to solve for (copied). @param params validated here.
  explicit PositionIkSolver(Chain chain, const PositionIkParams& params = {})
      : params_((params.validate(), params)), chain_(std::move(chain)), inverse_(params.inverse) {}

  /// Solves p_tip(q) = target from q0 (clamped into the limits first). If
  /// that attempt stalls or hits the iteration cap, up to params.restarts
  /// more start from angles spread deterministically over the joint ranges;
  /// the first that converges (or else the one with the least residual) is
  /// returned, with the iterations of all attempts counted.
  /// @param target p*, m, in the chain's base frame.
  /// @param q0 starting joint angles, rad.
  /// @param ws a workspace of this chain (reused; no allocation with fixed Dofs).
  template <class TDerived, class QDerived>
  [[nodiscard]] Result solve(const Eigen::MatrixBase<TDerived>& target,
                             const Eigen::MatrixBase<QDerived>& q0, Workspace& ws) const {
    if (target.size() != 3 || q0.size() != chain_.dofs())
      throwInvalidArgument("PositionIkSolver::solve", "expected a target of 3 and q0 of ",
                           chain_.dofs(), " entries, got ", target.size(), " and ", q0.size());
    if (!target.allFinite() || !q0.allFinite())
      throwInvalidArgument("PositionIkSolver::solve", "target and q0 must be finite");
    const Vector3 goal = target;
    JointVector start = q0;
    Result best = solveFrom(goal, start, ws);
    int iterations = best.iterations;
    for (int k = 1;
         k <= params_.restarts && !best.converged && best.reason != IkStopReason::Unreachable;
         ++k) {
      // Golden-ratio fractions of each joint's range: a different,
      // well-spread start for every attempt and joint.
      for (Index i = 0; i < chain_.dofs(); ++i) {
        const double f = std::fmod(
            0.5 + 0.6180339887498949 * double(k) + 0.41421356237309515 * double(i * k), 1.0);
        start[i] = chain_.lowerLimits()[i] +
                   Scalar(0.05 + 0.9 * f) * (chain_.upperLimits()[i] - chain_.lowerLimits()[i]);
      }
      Result attempt = solveFrom(goal, start, ws);
      iterations += attempt.iterations;
      if (attempt.converged || attempt.residual < best.residual) best = attempt;
    }
    best.iterations = iterations;
    return best;
  }

  /// As above with a temporary workspace (allocates only with Dynamic Dofs).
  template <class TDerived, class QDerived>
  [[nodiscard]] Result solve(const Eigen::MatrixBase<TDerived>& target,
                             const Eigen::MatrixBase<QDerived>& q0) const {
    Workspace ws = chain_.makeWorkspace();
    return solve(target, q0, ws);
  }

  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  [[nodiscard]] const PositionIkParams& params() const noexcept { return params_; }

 private:
  /// One local attempt from q0.
  Result solveFrom(const Vector3& goal, const JointVector& q0, Workspace& ws) const {
    Result res;
    res.q = chain_.clampToLimits(q0);
    Vector3 error = goal - chain_.forwardKinematics(res.q, ws).translation();
    res.residual = error.norm();
    const Scalar tol = static_cast<Scalar>(params_.tolerance);
    if ((goal - chain_.firstJointOrigin()).norm() > chain_.reach() + tol) {
      chain_.computeJacobian(res.q, ws);
      res.manipulability = Inverse::manipulability(ws.jacobian().template topRows<3>());
      res.reason = IkStopReason::Unreachable;
      return res;
    }
    const Scalar maxTask = static_cast<Scalar>(params_.maxTaskStep);
    const Scalar maxJoint = static_cast<Scalar>(params_.maxJointStep);
    const Scalar minGain = static_cast<Scalar>(params_.stallImprovement);
    int noProgress = 0;
    typename Chain::PositionJacobian jac(3, chain_.dofs());
    while (res.residual > tol) {
      if (res.iterations >= params_.maxIterations) {
        res.reason = IkStopReason::IterationLimit;
        return res;
      }
      const Vector3 dP = error * std::min(Scalar(1), maxTask / res.residual);
      chain_.computeJacobian(res.q, ws);
      jac = ws.jacobian().template topRows<3>();
      typename Inverse::Step step = inverse_.step(jac, dP);
      bool locked = false;
      for (Index i = 0; i < chain_.dofs(); ++i) {
        const bool atUpper = res.q[i] >= chain_.upperLimits()[i] && step.dtheta[i] > Scalar(0);
        const bool atLower = res.q[i] <= chain_.lowerLimits()[i] && step.dtheta[i] < Scalar(0);
        if (atUpper || atLower) {
          jac.col(i).setZero();
          locked = true;
        }
      }
      if (locked) step = inverse_.step(jac, dP);
      res.manipulability = step.manipulability;
      const Scalar largest = step.dtheta.cwiseAbs().maxCoeff();
      if (largest > maxJoint) step.dtheta *= maxJoint / largest;
      res.q = chain_.clampToLimits(res.q + step.dtheta);
      ++res.iterations;
      error = goal - chain_.forwardKinematics(res.q, ws).translation();
      const Scalar residual = error.norm();
      noProgress = (residual < res.residual - minGain) ? 0 : noProgress + 1;
      res.residual = residual;
      if (noProgress >= params_.stallIterations && residual > tol) {
        res.reason = IkStopReason::Stalled;
        return res;
      }
    }
    if (res.iterations == 0) {  // q0 already met the target: w at q0
      chain_.computeJacobian(res.q, ws);
      res.manipulability = Inverse::manipulability(ws.jacobian().template topRows<3>());
    }
    res.converged = true;
    res.reason = IkStopReason::Converged;
    return res;
  }

  PositionIkParams params_;
  Chain chain_;
  Inverse inverse_;
};

}  // namespace aegsbfn
