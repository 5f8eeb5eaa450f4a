// aegsbfn/kinematics/singularity_robust_inverse.hpp - the singularity-robust
// inverse of Nakamura & Hanafusa (1984), eqs. (18)-(19) of the paper:
//
//   dtheta = J^T (J J^T + k_s I)^-1 dP                                  (18)
//   k_s    = k0 (1 - w / w0)^2  if w < w0,  else 0                      (19)
//   w      = sqrt(det(J J^T))                     (manipulability, Yoshikawa)
//
// Away from singularities (w >= w0) the step is the least-norm solution of
// J dtheta = dP (the Moore-Penrose step for a full-rank J); as w falls below
// w0 a damping k_s grows smoothly from 0 to k0 and keeps the step bounded.
// The small TaskDim x TaskDim system is solved with a Cholesky (LLT)
// factorization, falling back to LDLT if rounding made it indefinite; with
// fixed TaskDim and Dofs a step allocates no heap memory.
//
// Thread safety: immutable after construction; step() is const and reentrant.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// Parameters of eq. (19). Defaults are the paper's stamping values.
/// Units follow J J^T: for a position task with J in m/rad, k0 is in m^2 and
/// w in m^3 (w of a TaskDim-row task has the units of J to the power TaskDim).
struct SingularityRobustParams {
  double k0 = 0.01;   ///< damping at w = 0 (k0 >= 0; 0 disables damping)
  double w0 = 0.003;  ///< manipulability below which damping acts (w0 > 0)

  /// Throws std::invalid_argument listing every bad field.
  void validate() const {
    ProblemList problems("SingularityRobustParams");
    problems.requireNonNegative("k0", k0);
    problems.requirePositive("w0", w0);
    problems.throwIfAny();
  }
};

/// The singularity-robust inverse step of eqs. (18)-(19).
/// @tparam TaskDim rows of J (task dimension: 3 for a position task), or Dynamic.
/// @tparam Dofs columns of J (joints), or Dynamic.
/// @tparam Scalar float or double.
template <int TaskDim, int Dofs, class Scalar = double>
class SingularityRobustInverse {
  static_assert(isValidDimension<TaskDim> && isValidDimension<Dofs>,
                "SingularityRobustInverse: dimensions must be > 0 or aegsbfn::Dynamic");
  static_assert(std::is_floating_point_v<Scalar>,
                "SingularityRobustInverse: Scalar must be float or double");

 public:
  static constexpr int TaskDimAtCompileTime = TaskDim;
  static constexpr int DofsAtCompileTime = Dofs;
  using TaskVector = Vector<Scalar, TaskDim>;
  using JointVector = Vector<Scalar, Dofs>;
  using TaskMatrix = Matrix<Scalar, TaskDim, TaskDim>;

  /// The result of one step, as values.
  struct Step {
    JointVector dtheta;     ///< joint step, rad (eq. 18)
    Scalar manipulability;  ///< w = sqrt(det(J J^T)) (det clamped at 0)
    Scalar damping;         ///< k_s of eq. (19)
  };

  /// @param params k0, w0; validated here (std::invalid_argument on bad values).
  explicit SingularityRobustInverse(const SingularityRobustParams& params = {})
      : params_((params.validate(), params)),
        k0_(static_cast<Scalar>(params.k0)),
        w0_(static_cast<Scalar>(params.w0)) {}

  /// One step of eq. (18).
  /// @param jacobian J, TaskDim x Dofs (e.g. m/rad for a position task).
  /// @param taskStep dP, TaskDim (e.g. m).
  template <class JDerived, class PDerived>
  [[nodiscard]] Step step(const Eigen::MatrixBase<JDerived>& jacobian,
                          const Eigen::MatrixBase<PDerived>& taskStep) const {
    checkSizes(jacobian, taskStep);
    const Index m = jacobian.rows();
    TaskMatrix a(m, m);
    a.noalias() = jacobian * jacobian.transpose();
    const Scalar w = manipulabilityOfGram(a);
    const Scalar k = damping(w);
    a.diagonal().array() += k;
    TaskVector y(m);
    Eigen::LLT<TaskMatrix> llt(a);
    if (llt.info() == Eigen::Success) {
      y = llt.solve(taskStep);
    } else {
      Eigen::LDLT<TaskMatrix> ldlt(a);
      y = ldlt.solve(taskStep);
    }
    Step out{JointVector(jacobian.cols()), w, k};
    out.dtheta.noalias() = jacobian.transpose() * y;
    return out;
  }

  /// w = sqrt(det(J J^T)), with a negative rounded determinant clamped at 0.
  template <class JDerived>
  [[nodiscard]] static Scalar manipulability(const Eigen::MatrixBase<JDerived>& jacobian) {
    TaskMatrix a(jacobian.rows(), jacobian.rows());
    a.noalias() = jacobian * jacobian.transpose();
    return manipulabilityOfGram(a);
  }

  /// k_s of eq. (19) for a manipulability w.
  [[nodiscard]] Scalar damping(Scalar w) const noexcept {
    if (!(w < w0_)) return Scalar(0);
    const Scalar r = Scalar(1) - w / w0_;
    return k0_ * r * r;
  }

  [[nodiscard]] const SingularityRobustParams& params() const noexcept { return params_; }

 private:
  static Scalar manipulabilityOfGram(const TaskMatrix& a) {
    const Scalar det = a.determinant();
    return std::sqrt(std::max(det, Scalar(0)));
  }

  static std::string dimName(int d) { return d == Dynamic ? std::string("any") : concat(d); }

  template <class JDerived, class PDerived>
  static void checkSizes(const Eigen::MatrixBase<JDerived>& jacobian,
                         const Eigen::MatrixBase<PDerived>& taskStep) {
    static_assert(TaskDim == Dynamic || JDerived::RowsAtCompileTime == Dynamic ||
                      JDerived::RowsAtCompileTime == TaskDim,
                  "SingularityRobustInverse: J has the wrong number of rows");
    static_assert(Dofs == Dynamic || JDerived::ColsAtCompileTime == Dynamic ||
                      JDerived::ColsAtCompileTime == Dofs,
                  "SingularityRobustInverse: J has the wrong number of columns");
    static_assert(PDerived::ColsAtCompileTime == 1,
                  "SingularityRobustInverse: dP must be a column vector");
    const bool rowsOk = (TaskDim == Dynamic || jacobian.rows() == TaskDim);
    const bool colsOk = (Dofs == Dynamic || jacobian.cols() == Dofs);
    if (!rowsOk || !colsOk || taskStep.size() != jacobian.rows() || jacobian.rows() == 0 ||
        jacobian.cols() == 0)
      throwInvalidArgument("SingularityRobustInverse::step", "expected J of ", dimName(TaskDim),
                           " x ", dimName(Dofs), " and dP of J.rows() entries, got J of ",
                           jacobian.rows(), " x ", jacobian.cols(), " and dP of ", taskStep.size());
  }

  SingularityRobustParams params_;
  Scalar k0_;
  Scalar w0_;
};

}  // namespace aegsbfn
