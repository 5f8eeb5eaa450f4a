// kinematics_test_support.hpp - chains, random configurations and finite
// differences shared by the kinematics tests.
#pragma once

#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/kinematics/hoap1_legs.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "test_types.hpp"

namespace aegsbfn::test {

/// Instantiations for a chain of N joints: fixed N and Dynamic (sized N at
/// run time), float and double.
template <int N>
using ChainConfigs = std::tuple<Config<N, float>, Config<N, double>, Config<Dynamic, float, N>,
                                Config<Dynamic, double, N>>;

/// The same chain as a SerialChain<Dofs, Scalar> (rebuilt from its parts).
template <int Dofs, class Scalar, int FromDofs>
SerialChain<Dofs, Scalar> asChain(const SerialChain<FromDofs, Scalar>& c) {
  return SerialChain<Dofs, Scalar>(c.baseTransform(), c.joints(), c.tipOffset());
}

/// A HOAP-1 leg as a SerialChain<Dofs, Scalar> (Dofs = 6 or Dynamic).
template <int Dofs, class Scalar>
SerialChain<Dofs, Scalar> hoap1Leg(LegSide side, LegDirection direction) {
  return asChain<Dofs, Scalar>(hoap1LegChain<Scalar>(side, direction));
}

/// A planar arm in the x-y plane: joints about z, link i of length lengths[i]
/// along the x axis of the frame after joint i.
template <int Dofs, class Scalar>
SerialChain<Dofs, Scalar> planarArm(const std::vector<double>& lengths) {
  using Chain = SerialChain<Dofs, Scalar>;
  std::vector<typename Chain::Joint> joints(lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    joints[i].name = concat("j", i);
    joints[i].axis = Chain::Vector3::UnitZ();
    joints[i].origin = Chain::Transform::Identity();
    if (i > 0) joints[i].origin.translation().x() = static_cast<Scalar>(lengths[i - 1]);
  }
  typename Chain::Transform tip = Chain::Transform::Identity();
  tip.translation().x() = static_cast<Scalar>(lengths.back());
  return Chain(Chain::Transform::Identity(), std::move(joints), tip);
}

/// A uniformly random rotation (from a normalized Gaussian quaternion).
inline Eigen::Matrix3d randomRotation(RandomStream& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

inline Eigen::Isometry3d randomTransform(RandomStream& rng, double scale) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = randomRotation(rng);
  t.translation() = scale * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  return t;
}

/// A chain with random axes, origins, base and tip (no limits).
template <int Dofs, class Scalar>
SerialChain<Dofs, Scalar> randomChain(RandomStream& rng, Index n) {
  using Chain = SerialChain<Dofs, Scalar>;
  std::vector<typename Chain::Joint> joints(static_cast<std::size_t>(n));
  for (auto& j : joints) {
    j.origin = randomTransform(rng, 0.1).cast<Scalar>();
    j.axis = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).cast<Scalar>();
  }
  return Chain(randomTransform(rng, 0.1).cast<Scalar>(), std::move(joints),
               randomTransform(rng, 0.1).cast<Scalar>());
}

/// Random angles: uniform in the limits where finite, else in [-pi, pi].
template <int Dofs, class Scalar>
Vector<Scalar, Dofs> randomAngles(const SerialChain<Dofs, Scalar>& chain, RandomStream& rng,
                                  double shrink = 1.0) {
  Vector<Scalar, Dofs> q(chain.dofs());
  for (Index i = 0; i < chain.dofs(); ++i) {
    double lo = std::isfinite(chain.lowerLimits()[i]) ? double(chain.lowerLimits()[i]) : -3.14;
    double hi = std::isfinite(chain.upperLimits()[i]) ? double(chain.upperLimits()[i]) : 3.14;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo) * shrink;
    q[i] = static_cast<Scalar>(rng.uniform(mid - half, mid + half));
  }
  return q;
}

/// Central finite differences of the tip position (rows 0-2) and of the tip
/// orientation (rows 3-5, from the rotation vector of R(q+h) R(q-h)^T).
template <int Dofs, class Scalar>
Matrix<Scalar, 6, Dofs> finiteDifferenceJacobian(const SerialChain<Dofs, Scalar>& chain,
                                                 const Vector<Scalar, Dofs>& q, Scalar h) {
  auto ws = chain.makeWorkspace();
  Matrix<Scalar, 6, Dofs> j(6, chain.dofs());
  for (Index i = 0; i < chain.dofs(); ++i) {
    Vector<Scalar, Dofs> qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const typename SerialChain<Dofs, Scalar>::Transform tp = chain.forwardKinematics(qp, ws);
    const typename SerialChain<Dofs, Scalar>::Transform tm = chain.forwardKinematics(qm, ws);
    j.template block<3, 1>(0, i) = (tp.translation() - tm.translation()) / (2 * h);
    const Eigen::AngleAxis<Scalar> aa(
        Eigen::Matrix<Scalar, 3, 3>(tp.linear() * tm.linear().transpose()));
    j.template block<3, 1>(3, i) = aa.axis() * aa.angle() / (2 * h);
  }
  return j;
}

}  // namespace aegsbfn::test
