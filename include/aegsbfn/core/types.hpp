// aegsbfn/core/types.hpp - vector and matrix aliases over Eigen.
//
// Every dimension is a compile-time int: a positive value fixes it, and
// aegsbfn::Dynamic (= Eigen::Dynamic) defers it to run time. Fixed sizes let
// Eigen keep small vectors on the stack and unroll loops; Dynamic is there for
// dimensions known only from a configuration file.
#pragma once

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"

namespace aegsbfn {

using Index = Eigen::Index;

/// Marks a dimension whose size is chosen at run time.
inline constexpr int Dynamic = Eigen::Dynamic;

/// Column vector of Dim entries (Dim may be Dynamic).
template <class Scalar, int Dim>
using Vector = Eigen::Matrix<Scalar, Dim, 1>;

/// Rows x Cols matrix, column-major (either may be Dynamic).
template <class Scalar, int Rows, int Cols>
using Matrix = Eigen::Matrix<Scalar, Rows, Cols>;

/// Dynamic-length column vector.
template <class Scalar>
using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

/// Dynamic matrix.
template <class Scalar>
using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// True when Dim is a valid compile-time dimension (positive or Dynamic).
template <int Dim>
inline constexpr bool isValidDimension = (Dim > 0) || (Dim == Dynamic);

}  // namespace aegsbfn
