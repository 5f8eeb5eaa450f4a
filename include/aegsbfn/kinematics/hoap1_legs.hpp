// aegsbfn/kinematics/hoap1_legs.hpp - the legs of the Fujitsu HOAP-1 as
// 6-joint serial chains, for the stamping task's inverse kinematics (paper
// §4.2, eqs. 17-19): from the pelvis to the idle foot, and from the
// supporting foot to the pelvis.
//
// Frames (models/hoap1/README.md, "Conventions"): x forward, y left,
// z up; the pelvis frame sits midway between the hip centres. Joints, proximal
// to distal: hip yaw (z), hip roll (x), hip pitch (y), knee (y), ankle pitch
// (y), ankle roll (x). The three hip axes meet at the hip centre (0, +-0.039, 0);
// the knee is 0.097 m below it, the ankle (pitch and roll axes meeting) 0.100 m
// below the knee, and the chain's foot point is on the sole plane 0.040 m
// below the ankle. Zero angles: leg straight and vertical. Signs: hip flexion
// negative, knee flexion positive, ankle dorsiflexion negative; roll positive
// moves the distal part to the robot's left. Limits: models/hoap1/README.md.
//
// Directions:
//  - PelvisToFoot: base frame = pelvis, tip = sole point; q in the order
//    (hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll).
//  - FootToPelvis: base frame = the sole point with the foot's orientation,
//    tip = pelvis frame; the same joints in reverse order (ankle roll first)
//    with negated axes, so q_footToPelvis[k] = q_pelvisToFoot[5 - k] with the
//    same values, and tip(q_r) = tip_pelvisToFoot(q)^-1.
//
// Thread safety: the factories are pure functions.
#pragma once

#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"

namespace aegsbfn {

enum class LegSide { Left, Right };
enum class LegDirection { PelvisToFoot, FootToPelvis };

/// HOAP-1 leg geometry, m (models/hoap1/README.md, "Kinematic numbers").
struct Hoap1LegGeometry {
  static constexpr double hipHalfWidth = 0.039;                     ///< |y| of each hip centre
  static constexpr double thigh = 0.097;                            ///< hip centre -> knee
  static constexpr double shank = 0.100;                            ///< knee -> ankle
  static constexpr double ankleHeight = 0.040;                      ///< ankle axes -> sole plane
  static constexpr double legLength = thigh + shank + ankleHeight;  ///< 0.237
};

/// Joint names (side prefix "r_" or "l_" + these), proximal to distal.
inline constexpr std::string_view hoap1LegJointNames[6] = {"hip_yaw", "hip_roll",    "hip_pitch",
                                                           "knee",    "ankle_pitch", "ankle_roll"};

/// HOAP-1 joint limits of one leg, degrees, proximal to distal (models/hoap1/README.md).
struct Hoap1LegLimitsDeg {
  double lower[6];
  double upper[6];
};

[[nodiscard]] constexpr Hoap1LegLimitsDeg hoap1LegLimitsDeg(LegSide side) noexcept {
  if (side == LegSide::Right) return {{-90, -30, -115, 0, -60, -18}, {30, 20, 70, 120, 60, 18}};
  return {{-30, -20, -115, 0, -60, -18}, {90, 30, 70, 120, 60, 18}};
}

/// A HOAP-1 leg chain built directly from the published numbers.
/// @tparam Scalar float or double.
/// @param side which leg. @param direction pelvis -> foot or foot -> pelvis.
template <class Scalar = double>
[[nodiscard]] SerialChain<6, Scalar> hoap1LegChain(LegSide side, LegDirection direction) {
  using Chain = SerialChain<6, Scalar>;
  using Transform = typename Chain::Transform;
  using Vector3 = typename Chain::Vector3;
  const Hoap1LegLimitsDeg lim = hoap1LegLimitsDeg(side);
  const double deg = std::numbers::pi / 180.0;
  const double y = (side == LegSide::Left ? 1.0 : -1.0) * Hoap1LegGeometry::hipHalfWidth;
  const Vector3 axes[6] = {Vector3::UnitZ(), Vector3::UnitX(), Vector3::UnitY(),
                           Vector3::UnitY(), Vector3::UnitY(), Vector3::UnitX()};
  const Vector3 offsets[6] = {Vector3(0, static_cast<Scalar>(y), 0),
                              Vector3::Zero(),
                              Vector3::Zero(),
                              Vector3(0, 0, static_cast<Scalar>(-Hoap1LegGeometry::thigh)),
                              Vector3(0, 0, static_cast<Scalar>(-Hoap1LegGeometry::shank)),
                              Vector3::Zero()};
  const std::string prefix = side == LegSide::Left ? "l_" : "r_";
  std::vector<typename Chain::Joint> joints(6);
  for (int i = 0; i < 6; ++i) {
    auto& j = joints[static_cast<std::size_t>(i)];
    j.name = prefix + std::string(hoap1LegJointNames[i]);
    j.origin = Transform::Identity();
    j.origin.translation() = offsets[i];
    j.axis = axes[i];
    j.lower = static_cast<Scalar>(lim.lower[i] * deg);
    j.upper = static_cast<Scalar>(lim.upper[i] * deg);
  }
  Transform sole = Transform::Identity();
  sole.translation() = Vector3(0, 0, static_cast<Scalar>(-Hoap1LegGeometry::ankleHeight));
  Chain down(Transform::Identity(), std::move(joints), sole);
  return direction == LegDirection::PelvisToFoot ? down : down.reversed();
}

/// The sole point in the frame of a foot link whose origin is at the ankle
/// axes (the assumed URDF convention; pass another offset if the model differs).
[[nodiscard]] inline Eigen::Isometry3d hoap1SoleOffset() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0, 0, -Hoap1LegGeometry::ankleHeight);
  return t;
}

/// A HOAP-1 leg chain built from a robot model (e.g. models/hoap1/hoap1.urdf
/// read by aegsbfn::readUrdf). The path between the two links must hold the
/// six leg joints (fixed joints are folded in).
/// @param pelvisLink the link whose frame is the pelvis frame.
/// @param footLink the link after the ankle roll joint.
/// @param soleInFoot the sole point's frame in the foot link's frame.
template <class Scalar = double>
[[nodiscard]] SerialChain<6, Scalar> hoap1LegChainFromModel(
    const RobotModel& model, std::string_view pelvisLink, std::string_view footLink,
    LegDirection direction, const Eigen::Isometry3d& soleInFoot = hoap1SoleOffset()) {
  using Chain = SerialChain<6, Scalar>;
  if (direction == LegDirection::PelvisToFoot)
    return Chain::fromModel(model, pelvisLink, footLink, soleInFoot);
  return Chain::fromModel(model, footLink, pelvisLink, Eigen::Isometry3d::Identity(), soleInFoot);
}

}  // namespace aegsbfn
