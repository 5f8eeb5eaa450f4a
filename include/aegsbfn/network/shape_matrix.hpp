// aegsbfn/network/shape_matrix.hpp - the shape matrix M of the Gaussian units.
//
// Every unit of a GaussianSoftmaxNetwork has the activation
//   a_i(s) = exp(-1/2 || M (s - c_i) ||^2)                        (paper eq. 9)
// so M sets the width of a unit along each state direction: a diagonal entry
// m_k means the activation falls to exp(-1/2) at |s_k - c_k| = 1/m_k. Both
// experiments of the paper use a diagonal M; a full (invertible) matrix is
// accepted as well, for correlated state dimensions.
//
// Thread safety: immutable after construction; safe to share.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "aegsbfn/core/dimension.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// @tparam StateDim state dimension (fixed > 0, or Dynamic).
/// @tparam Scalar float or double.
template <int StateDim, class Scalar = double>
class ShapeMatrix {
  static_assert(isValidDimension<StateDim>, "ShapeMatrix: StateDim must be > 0 or Dynamic");
  static_assert(std::is_floating_point_v<Scalar>, "ShapeMatrix: Scalar must be float or double");

 public:
  static constexpr int StateDimAtCompileTime = StateDim;
  using StateVector = Vector<Scalar, StateDim>;
  using MatrixType = Matrix<Scalar, StateDim, StateDim>;

  /// A diagonal M = diag(entries); every entry must be finite and > 0.
  /// @param entries one entry per state dimension, in 1/(state unit).
  static ShapeMatrix diagonal(const Eigen::Ref<const VectorX<Scalar>>& entries) {
    const Dimension<StateDim> dim = checkedDimension(entries.size(), "diagonal entries");
    for (Index k = 0; k < entries.size(); ++k) {
      if (!(std::isfinite(entries(k)) && entries(k) > Scalar(0)))
        throwInvalidArgument("ShapeMatrix", "diagonal entry ", k, " must be finite and > 0, got ",
                             entries(k));
    }
    ShapeMatrix m(dim);
    m.diagonal_ = entries;
    m.matrix_ = m.diagonal_.asDiagonal();
    m.isDiagonal_ = true;
    return m;
  }

  /// The same positive entry on every diagonal position.
  static ShapeMatrix uniform(Index stateDim, Scalar entry) {
    return diagonal(VectorX<Scalar>::Constant(stateDim, entry));
  }

  /// A full M; must be square, finite and invertible (else some direction of
  /// the state space would have infinite width).
  static ShapeMatrix full(const Eigen::Ref<const MatrixX<Scalar>>& matrix) {
    if (matrix.rows() != matrix.cols())
      throwInvalidArgument("ShapeMatrix", "expected a square matrix, got ", matrix.rows(), "x",
                           matrix.cols());
    const Dimension<StateDim> dim = checkedDimension(matrix.rows(), "rows");
    if (!matrix.allFinite())
      throwInvalidArgument("ShapeMatrix", "expected finite entries, got a NaN or Inf");
    const Eigen::FullPivLU<MatrixX<Scalar>> lu(matrix);
    if (lu.rank() < matrix.rows())
      throwInvalidArgument("ShapeMatrix", "expected an invertible matrix, got rank ", lu.rank(),
                           " of ", matrix.rows());
    ShapeMatrix m(dim);
    m.matrix_ = matrix;
    m.diagonal_ = m.matrix_.diagonal();
    m.isDiagonal_ = matrix.isDiagonal(Scalar(0));
    return m;
  }

  [[nodiscard]] Index dim() const noexcept { return dim_.value(); }
  [[nodiscard]] bool isDiagonal() const noexcept { return isDiagonal_; }
  [[nodiscard]] const MatrixType& matrix() const noexcept { return matrix_; }
  /// The diagonal of M (for a diagonal M, all of it).
  [[nodiscard]] const StateVector& diagonalEntries() const noexcept { return diagonal_; }

  /// out = M x, without allocating on fixed sizes.
  template <class In, class Out>
  void apply(const Eigen::MatrixBase<In>& x, Eigen::MatrixBase<Out>& out) const {
    if (isDiagonal_)
      out.noalias() = diagonal_.cwiseProduct(x);
    else
      out.noalias() = matrix_ * x;
  }

 private:
  explicit ShapeMatrix(Dimension<StateDim> dim) : dim_(dim) {}

  static Dimension<StateDim> checkedDimension(Index n, const char* what) {
    if constexpr (StateDim == Dynamic) {
      if (n <= 0) throwInvalidArgument("ShapeMatrix", "expected at least 1 ", what, ", got ", n);
      return Dimension<StateDim>(n, "ShapeMatrix");
    } else {
      if (n != StateDim)
        throwInvalidArgument("ShapeMatrix", "expected ", StateDim, " ", what, ", got ", n);
      return Dimension<StateDim>();
    }
  }

  Dimension<StateDim> dim_;
  MatrixType matrix_;
  StateVector diagonal_;
  bool isDiagonal_ = true;
};

}  // namespace aegsbfn
