// aegsbfn/kinematics/serial_chain.hpp - a serial chain of revolute joints:
// forward kinematics of the tip frame and the geometric Jacobian.
//
// The chain is a product of fixed and joint transforms,
//   T_tip(q) = B * O_1 * R(a_1, q_1) * O_2 * R(a_2, q_2) * ... * O_n * R(a_n, q_n) * E,
// with B the base transform, O_i the origin of joint i in the frame before it,
// a_i its unit axis in its own frame, R(a, q) the rotation by q about a and E
// the tip offset. It provides the Jacobian J that eq. (18) of the paper
// (the singularity-robust inverse, Nakamura & Hanafusa) inverts: column i is
// z_i x (p_tip - p_i) (linear rows) over z_i (angular rows), z_i and p_i the
// axis and origin of joint i in the base frame.
//
// Model vs workspace (as Pinocchio's Model/Data): a SerialChain is the constant
// description; a SerialChain::Workspace holds the per-call buffers (joint
// frames, tip frame, Jacobian). With a fixed Dofs, forwardKinematics() and
// computeJacobian() allocate no heap memory; with Dynamic, the workspace is
// sized once by makeWorkspace() and the calls allocate nothing either.
//
// Lengths in metres, angles in radians.
// Thread safety: a SerialChain is immutable after construction and may be
// shared between threads; a Workspace belongs to one thread at a time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/dimension.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"

namespace aegsbfn {

/// Which rows computeJacobian() fills.
enum class JacobianRows {
  Linear,  ///< rows 0-2: d p_tip / d q (m/rad)
  Full     ///< rows 0-2 linear, rows 3-5 angular: the axes z_i (rad/s per rad/s)
};

/// One revolute joint of a chain, as given to the SerialChain constructor.
/// @tparam Scalar float or double.
template <class Scalar = double>
struct ChainJoint {
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  std::string name;                          ///< for messages and docs
  Transform origin = Transform::Identity();  ///< joint frame in the previous frame
  Vector3 axis = Vector3::UnitZ();           ///< rotation axis in the joint frame; normalized
  Scalar lower = -std::numeric_limits<Scalar>::infinity();  ///< rad
  Scalar upper = std::numeric_limits<Scalar>::infinity();   ///< rad
};

/// A serial chain of revolute joints (see the file comment for the formula).
/// @tparam Dofs number of joints, fixed (> 0) or aegsbfn::Dynamic.
/// @tparam Scalar float or double.
template <int Dofs, class Scalar = double>
class SerialChain {
  static_assert(isValidDimension<Dofs>, "SerialChain<Dofs>: Dofs must be > 0 or aegsbfn::Dynamic");
  static_assert(std::is_floating_point_v<Scalar>, "SerialChain: Scalar must be float or double");

 public:
  static constexpr int DofsAtCompileTime = Dofs;
  using ScalarType = Scalar;
  using Joint = ChainJoint<Scalar>;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using JointVector = Vector<Scalar, Dofs>;
  using PositionJacobian = Matrix<Scalar, 3, Dofs>;
  using SpatialJacobian = Matrix<Scalar, 6, Dofs>;

  /// Per-call buffers. Make one with makeWorkspace() and reuse it.
  class Workspace {
   public:
    /// The tip frame in the base frame after the last forwardKinematics().
    [[nodiscard]] const Transform& tip() const noexcept { return tip_; }
    /// Column i: the axis z_i of joint i in the base frame (unit).
    [[nodiscard]] const Matrix<Scalar, 3, Dofs>& jointAxes() const noexcept { return axes_; }
    /// Column i: the origin p_i of joint i in the base frame, m.
    [[nodiscard]] const Matrix<Scalar, 3, Dofs>& jointOrigins() const noexcept { return origins_; }
    /// The Jacobian after the last computeJacobian(): rows 0-2 linear; rows
    /// 3-5 angular, valid only when JacobianRows::Full was requested.
    [[nodiscard]] const SpatialJacobian& jacobian() const noexcept { return jacobian_; }
    [[nodiscard]] Index dofs() const noexcept { return axes_.cols(); }

   private:
    friend class SerialChain;
    explicit Workspace(Index n) : axes_(3, n), origins_(3, n), jacobian_(6, n) {
      axes_.setZero();
      origins_.setZero();
      jacobian_.setZero();
    }
    Transform tip_ = Transform::Identity();
    Matrix<Scalar, 3, Dofs> axes_;
    Matrix<Scalar, 3, Dofs> origins_;
    SpatialJacobian jacobian_;
  };

  /// Builds a chain from its parts; checks them all and reports every problem
  /// in one std::invalid_argument.
  /// @param base transform from the chain's base frame to the frame of joint 1's origin.
  /// @param joints the revolute joints, base side first; exactly Dofs of them when fixed.
  /// @param tip the tip frame in the frame of the last joint (after its rotation).
  SerialChain(const Transform& base, std::vector<Joint> joints, const Transform& tip)
      : dofs_(checkedCount(joints.size()), "SerialChain: number of joints"),
        base_(base),
        tip_(tip),
        joints_(std::move(joints)),
        lower_(dofs_.value()),
        upper_(dofs_.value()) {
    ProblemList problems(concat("SerialChain<", dofsName(), ">"));
    checkTransform(problems, "base transform", base_);
    checkTransform(problems, "tip offset", tip_);
    for (std::size_t i = 0; i < joints_.size(); ++i) {
      Joint& j = joints_[i];
      const std::string what = concat("joint ", i, " ('", j.name, "')");
      checkTransform(problems, what + " origin", j.origin);
      const Scalar norm = j.axis.norm();
      if (!(std::isfinite(norm) && norm > Scalar(1e-6)))
        problems.add(what, " axis must be a finite non-zero vector, got (", j.axis.x(), ", ",
                     j.axis.y(), ", ", j.axis.z(), ")");
      else
        j.axis /= norm;
      if (std::isnan(j.lower) || std::isnan(j.upper) || !(j.lower <= j.upper))
        problems.add(what, " limits must satisfy lower <= upper, got [", j.lower, ", ", j.upper,
                     "]");
      lower_[static_cast<Index>(i)] = j.lower;
      upper_[static_cast<Index>(i)] = j.upper;
    }
    problems.throwIfAny();
  }

  /// Builds the chain along the joints from `baseLink` to `tipLink` of a model.
  /// Either link may be the upper one: when `tipLink` is above `baseLink`
  /// (e.g. foot -> pelvis) the chain is the reversed one (see reversed()).
  /// Fixed joints on the path fold into the neighbouring offsets.
  /// @param tipOffset the tip frame in the frame of `tipLink`.
  /// @param baseFrame the chain's base frame in the frame of `baseLink`.
  /// Throws std::invalid_argument if the links are missing or not on one
  /// branch, or if the path has a number of revolute joints other than Dofs.
  [[nodiscard]] static SerialChain fromModel(
      const RobotModel& model, std::string_view baseLink, std::string_view tipLink,
      const Eigen::Isometry3d& tipOffset = Eigen::Isometry3d::Identity(),
      const Eigen::Isometry3d& baseFrame = Eigen::Isometry3d::Identity()) {
    const std::string where = concat("SerialChain<", dofsName(), ">::fromModel");
    for (std::string_view link : {baseLink, tipLink})
      if (model.findLink(link) == nullptr)
        throwInvalidArgument(where, "model '", model.name, "' has no link '", link, "'");
    if (isBelow(model, tipLink, baseLink))
      return buildDown(model, baseLink, tipLink, tipOffset, baseFrame, where);
    if (isBelow(model, baseLink, tipLink))
      return buildDown(model, tipLink, baseLink, baseFrame, tipOffset, where).reversed();
    throwInvalidArgument(where, "links '", baseLink, "' and '", tipLink,
                         "' are not on one branch of model '", model.name,
                         "' (neither is below the other)");
  }

  /// The same chain traversed from tip to base: its base frame is this
  /// chain's tip frame and its tip frame is this chain's base frame, so
  /// reversed().tip(q_r) = tip(q)^-1. The joints come in reverse order with
  /// negated axes, so the angles map by order only: q_r[k] = q[n-1-k], with
  /// the same values and the limits carried along.
  [[nodiscard]] SerialChain reversed() const {
    const Index n = dofs();
    std::vector<Joint> rev(static_cast<std::size_t>(n));
    for (Index k = 0; k < n; ++k) {
      const Joint& j = joints_[static_cast<std::size_t>(n - 1 - k)];
      Joint& r = rev[static_cast<std::size_t>(k)];
      r.name = j.name;
      r.axis = -j.axis;
      r.lower = j.lower;
      r.upper = j.upper;
      r.origin = (k == 0)
                     ? tip_.inverse(Eigen::Isometry)
                     : joints_[static_cast<std::size_t>(n - k)].origin.inverse(Eigen::Isometry);
    }
    return SerialChain(
        Transform::Identity(), std::move(rev),
        joints_.front().origin.inverse(Eigen::Isometry) * base_.inverse(Eigen::Isometry));
  }

  /// A workspace sized for this chain.
  [[nodiscard]] Workspace makeWorkspace() const { return Workspace(dofs()); }

  /// Forward kinematics: fills the workspace's joint frames and tip frame.
  /// @param q joint angles, rad, size dofs().
  /// @return the tip frame in the base frame (a reference into ws).
  template <class Derived>
  const Transform& forwardKinematics(const Eigen::MatrixBase<Derived>& q, Workspace& ws) const {
    checkSizes(q, ws);
    Transform t = base_;
    for (Index i = 0; i < dofs(); ++i) {
      const Joint& j = joints_[static_cast<std::size_t>(i)];
      t = t * j.origin;
      ws.origins_.col(i) = t.translation();
      ws.axes_.col(i).noalias() = t.linear() * j.axis;
      const Matrix3 r = t.linear() * axisRotation(j.axis, static_cast<Scalar>(q[i]));
      t.linear() = r;
    }
    ws.tip_ = t * tip_;
    return ws.tip_;
  }

  /// Forward kinematics and the geometric Jacobian of the tip point in the
  /// base frame, into ws.jacobian().
  /// @param q joint angles, rad. @param rows Linear (3 rows) or Full (6 rows).
  template <class Derived>
  void computeJacobian(const Eigen::MatrixBase<Derived>& q, Workspace& ws,
                       JacobianRows rows = JacobianRows::Linear) const {
    forwardKinematics(q, ws);
    const Vector3 p = ws.tip_.translation();
    for (Index i = 0; i < dofs(); ++i) {
      const Vector3 z = ws.axes_.col(i);
      const Vector3 r = p - ws.origins_.col(i);
      ws.jacobian_.template block<3, 1>(0, i) = z.cross(r);
      if (rows == JacobianRows::Full) ws.jacobian_.template block<3, 1>(3, i) = z;
    }
  }

  /// Convenience: the 3 x n linear Jacobian by value.
  template <class Derived>
  [[nodiscard]] PositionJacobian positionJacobian(const Eigen::MatrixBase<Derived>& q,
                                                  Workspace& ws) const {
    computeJacobian(q, ws, JacobianRows::Linear);
    return ws.jacobian_.template topRows<3>();
  }

  /// Convenience: the 6 x n Jacobian (linear over angular) by value.
  template <class Derived>
  [[nodiscard]] SpatialJacobian spatialJacobian(const Eigen::MatrixBase<Derived>& q,
                                                Workspace& ws) const {
    computeJacobian(q, ws, JacobianRows::Full);
    return ws.jacobian_;
  }

  /// Convenience: the tip position in the base frame, m.
  template <class Derived>
  [[nodiscard]] Vector3 tipPosition(const Eigen::MatrixBase<Derived>& q, Workspace& ws) const {
    return forwardKinematics(q, ws).translation();
  }

  /// q with every angle clamped into [lower, upper].
  template <class Derived>
  [[nodiscard]] JointVector clampToLimits(const Eigen::MatrixBase<Derived>& q) const {
    return q.derived().cwiseMax(lower_).cwiseMin(upper_);
  }

  /// True when lower <= q <= upper entry-wise (false for NaN).
  template <class Derived>
  [[nodiscard]] bool withinLimits(const Eigen::MatrixBase<Derived>& q) const {
    return ((q.derived().array() >= lower_.array()) && (q.derived().array() <= upper_.array()))
        .all();
  }

  /// An upper bound on |p_tip - p_1| over all q: the sum of the offset
  /// lengths after joint 1's origin (joint 1's origin does not move with q), m.
  [[nodiscard]] Scalar reach() const {
    Scalar r = tip_.translation().norm();
    for (std::size_t i = 1; i < joints_.size(); ++i) r += joints_[i].origin.translation().norm();
    return r;
  }

  /// The origin of joint 1 in the base frame (independent of q), m.
  [[nodiscard]] Vector3 firstJointOrigin() const {
    return (base_ * joints_.front().origin).translation();
  }

  [[nodiscard]] Index dofs() const noexcept { return dofs_.value(); }
  [[nodiscard]] const JointVector& lowerLimits() const noexcept { return lower_; }
  [[nodiscard]] const JointVector& upperLimits() const noexcept { return upper_; }
  [[nodiscard]] const std::vector<Joint>& joints() const noexcept { return joints_; }
  [[nodiscard]] const Transform& baseTransform() const noexcept { return base_; }
  [[nodiscard]] const Transform& tipOffset() const noexcept { return tip_; }

  /// The rotation by angle q (rad) about the unit axis a (Rodrigues).
  [[nodiscard]] static Matrix3 axisRotation(const Vector3& a, Scalar q) {
    const Scalar c = std::cos(q), s = std::sin(q), v = Scalar(1) - c;
    Matrix3 r;
    r << c + a.x() * a.x() * v, a.x() * a.y() * v - a.z() * s, a.x() * a.z() * v + a.y() * s,
        a.y() * a.x() * v + a.z() * s, c + a.y() * a.y() * v, a.y() * a.z() * v - a.x() * s,
        a.z() * a.x() * v - a.y() * s, a.z() * a.y() * v + a.x() * s, c + a.z() * a.z() * v;
    return r;
  }

 private:
  static std::string dofsName() { return Dofs == Dynamic ? std::string("Dynamic") : concat(Dofs); }

  static Index checkedCount(std::size_t n) {
    if constexpr (Dofs != Dynamic) {
      if (static_cast<Index>(n) != Dofs)
        throwInvalidArgument(concat("SerialChain<", Dofs, ">"), "expected ", Dofs,
                             " revolute joints, got ", n);
    }
    return static_cast<Index>(n);
  }

  static void checkTransform(ProblemList& problems, const std::string& what, const Transform& t) {
    if (!t.matrix().allFinite()) {
      problems.add(what, " must be finite");
      return;
    }
    const Matrix3 r = t.linear();
    const Scalar err = (r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff();
    const Scalar tol = std::is_same_v<Scalar, float> ? Scalar(1e-4) : Scalar(1e-8);
    if (!(err <= tol) || !(r.determinant() > Scalar(0)))
      problems.add(what, " must have a proper rotation (orthonormal, det +1); |R^T R - I| = ", err);
  }

  template <class Derived>
  void checkSizes(const Eigen::MatrixBase<Derived>& q, const Workspace& ws) const {
    static_assert(Derived::ColsAtCompileTime == 1, "SerialChain: q must be a column vector");
    static_assert(Dofs == Dynamic || Derived::RowsAtCompileTime == Dynamic ||
                      Derived::RowsAtCompileTime == Dofs,
                  "SerialChain: q has the wrong compile-time size");
    if (q.size() != dofs() || ws.dofs() != dofs()) sizeError(q.size(), ws.dofs());
  }

  [[noreturn]] void sizeError(Index qSize, Index wsSize) const {
    throwInvalidArgument(concat("SerialChain<", dofsName(), ">"), "expected q and workspace of ",
                         dofs(), " joints, got q of ", qSize, " and a workspace of ", wsSize);
  }

  /// True when `lower` is `upper` or below it in the tree.
  static bool isBelow(const RobotModel& model, std::string_view lower, std::string_view upper) {
    std::string_view at = lower;
    for (std::size_t guard = 0; guard <= model.joints.size(); ++guard) {
      if (at == upper) return true;
      const aegsbfn::Joint* j = model.parentJoint(at);
      if (j == nullptr) return false;
      at = j->parent;
    }
    return false;  // a cycle: not a tree
  }

  static SerialChain buildDown(const RobotModel& model, std::string_view upperLink,
                               std::string_view lowerLink, const Eigen::Isometry3d& lowerOffset,
                               const Eigen::Isometry3d& upperFrame, const std::string& where) {
    const std::vector<const aegsbfn::Joint*> path = model.pathBetween(upperLink, lowerLink);
    std::vector<Joint> joints;
    std::string names;
    Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
    for (const aegsbfn::Joint* mj : path) {
      const Eigen::Isometry3d origin = pending * mj->origin.transform();
      if (mj->type == aegsbfn::Joint::Type::Fixed) {
        pending = origin;
        continue;
      }
      Joint j;
      j.name = mj->name;
      j.origin = origin.cast<Scalar>();
      j.axis = mj->axis.cast<Scalar>();
      j.lower = static_cast<Scalar>(mj->limits.lower);
      j.upper = static_cast<Scalar>(mj->limits.upper);
      joints.push_back(std::move(j));
      if (!names.empty()) names += ", ";
      names += mj->name;
      pending = Eigen::Isometry3d::Identity();
    }
    if (joints.empty())
      throwInvalidArgument(where, "the path '", upperLink, "' -> '", lowerLink,
                           "' has no revolute joint");
    if constexpr (Dofs != Dynamic) {
      if (static_cast<Index>(joints.size()) != Dofs)
        throwInvalidArgument(where, "expected ", Dofs, " revolute joints on the path '", upperLink,
                             "' -> '", lowerLink, "', got ", joints.size(), " (", names, ")");
    }
    const Eigen::Isometry3d base = upperFrame.inverse(Eigen::Isometry);
    return SerialChain(base.cast<Scalar>(), std::move(joints),
                       (pending * lowerOffset).cast<Scalar>());
  }

  Dimension<Dofs> dofs_;
  Transform base_;
  Transform tip_;
  std::vector<Joint> joints_;
  JointVector lower_;
  JointVector upper_;
};

}  // namespace aegsbfn
