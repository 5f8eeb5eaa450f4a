// aegsbfn/simbody/simbody_convert.hpp - conversions between the Eigen types
// of the library's interfaces and Simbody's SimTK types. No paper equation.
//
// Thread safety: pure functions.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn::simbody_convert {

[[nodiscard]] inline SimTK::Vec3 toVec3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

[[nodiscard]] inline SimTK::Mat33 toMat33(const Eigen::Matrix3d& m) {
  SimTK::Mat33 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}

/// The rotation part is orthonormalized by SimTK::Rotation.
[[nodiscard]] inline SimTK::Transform toTransform(const Eigen::Isometry3d& x) {
  const SimTK::Rotation rot(toMat33(x.linear()));
  return {rot, toVec3(x.translation())};
}

[[nodiscard]] inline Eigen::Isometry3d toIsometry(const SimTK::Transform& x) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    t.translation()[i] = x.p()[i];
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = x.R()[i][j];
  }
  return t;
}

}  // namespace aegsbfn::simbody_convert
