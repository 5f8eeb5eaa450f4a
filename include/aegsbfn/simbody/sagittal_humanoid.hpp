// aegsbfn/simbody/sagittal_humanoid.hpp - SagittalHumanoid, the planar plant
// of the chair stand-up task, and makeSagittalBlueprint, which lumps a
// RobotModel into it. No paper equation; this is the plant behind the
// stand-up task's step(): the state the learner sees (SagittalObservation)
// and the three servo targets it moves every 10 ms.
//
// Lumping (models/hoap1/README.md): every link is assigned to the segment of
// the nearest sagittal joint above it (`*hip_pitch` -> thighs, `*knee` ->
// shanks, `*ankle_pitch` -> feet) or, with none, to the trunk (HAT: trunk,
// head, arms, hip yaw/roll links). The other revolute joints are frozen at
// the reference posture (arms: shoulder pitch +pi/2, elbow -pi/2, so the
// hands are held forward instead of resting on the seat). Left and right
// masses and inertias are summed in each segment, computed in the reference
// posture with the legs straight; a segment's frame has world axes and its
// origin at the mean of its left and right joint centres, on y = 0. The
// trunk moves on a Planar mobilizer (x, z, pitch about +y), the legs on
// three pins about y whose limits are the intersection and whose effort is
// the sum of the left and right URDF limits. Collision spheres are moved to
// y = 0; coinciding left/right spheres become one with multiplicity 2, so
// the contact force of the pair is kept. The feet stand on the floor
// through their sole spheres (not welded) and the buttocks rest on the
// finite chair seat.
//
// Thread safety: one thread per object.
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/simbody/humanoid_plant.hpp"
#include "aegsbfn/simbody/plant_blueprint.hpp"
#include "aegsbfn/simbody/plant_core.hpp"
#include "aegsbfn/simbody/plant_options.hpp"

namespace aegsbfn {

/// The lumped segments of the sagittal model, in blueprint body order.
enum class SagittalSegment : Index { Trunk = 0, Thighs = 1, Shanks = 2, Feet = 3 };

struct SagittalModelOptions {
  /// Name suffixes of the three sagittal joints, hip to ankle; each must
  /// match exactly two joints (left and right).
  std::array<std::string, 3> joints{"hip_pitch", "knee", "ankle_pitch"};
  /// Angles of the frozen joints in the lumped model; others are 0.
  std::vector<NamedAngle> frozenPosture{{"r_shoulder_pitch", std::numbers::pi / 2},
                                        {"l_shoulder_pitch", std::numbers::pi / 2},
                                        {"r_elbow", -std::numbers::pi / 2},
                                        {"l_elbow", -std::numbers::pi / 2}};
};

namespace detail {

/// World poses of all links of a model in a posture (root at the origin).
[[nodiscard]] inline std::vector<std::pair<std::string, Eigen::Isometry3d>> linkPoses(
    const RobotModel& model, const std::vector<NamedAngle>& posture) {
  const Link& root = rootLink(model, "linkPoses");
  std::vector<std::pair<std::string, Eigen::Isometry3d>> poses{
      {root.name, Eigen::Isometry3d::Identity()}};
  for (const Joint* j : jointsTopDown(model, root.name)) {
    Eigen::Isometry3d parent = Eigen::Isometry3d::Identity();
    for (const auto& p : poses)
      if (p.first == j->parent) parent = p.second;
    double q = 0.0;
    for (const auto& a : posture)
      if (a.joint == j->name) q = a.angle;
    Eigen::Isometry3d x = parent * j->origin.transform();
    if (j->type == Joint::Type::Revolute) x.rotate(Eigen::AngleAxisd(q, j->axis.normalized()));
    poses.push_back({j->child, x});
  }
  return poses;
}

[[nodiscard]] inline bool endsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace detail

/// The lumped sagittal tree of a humanoid RobotModel (see the file comment).
/// Throws std::invalid_argument naming what is missing (a sagittal joint
/// without a left/right pair, a pitch axis that is not along y).
[[nodiscard]] inline PlantBlueprint makeSagittalBlueprint(const RobotModel& model,
                                                          const SagittalModelOptions& opt = {}) {
  constexpr std::string_view where = "makeSagittalBlueprint";
  const auto poses = detail::linkPoses(model, opt.frozenPosture);
  const auto poseOf = [&](const std::string& link) -> const Eigen::Isometry3d& {
    for (const auto& p : poses)
      if (p.first == link) return p.second;
    throwInvalidArgument(where, "link '", link, "' is not connected to the root");
  };
  static constexpr std::array<const char*, 4> names{"trunk", "thighs", "shanks", "feet"};
  PlantBlueprint bp;
  std::array<Eigen::Vector3d, 4> origin;
  origin.fill(Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<const Joint*> pair;
    for (const auto& j : model.joints)
      if (detail::endsWith(j.name, opt.joints[k])) pair.push_back(&j);
    if (pair.size() != 2 || pair[0]->type != Joint::Type::Revolute ||
        pair[1]->type != Joint::Type::Revolute)
      throwInvalidArgument(where, "expected two revolute joints named '*", opt.joints[k],
                           "' (left and right), found ", pair.size());
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    JointLimits lim{-1e300, 1e300, 1e300, 0.0};
    for (const Joint* j : pair) {
      const Eigen::Isometry3d x = poseOf(j->parent) * j->origin.transform();
      origin[k + 1] += 0.5 * x.translation();
      const Eigen::Vector3d a = x.linear() * j->axis.normalized();
      if (std::abs(a.y()) < 0.999)
        throwInvalidArgument(where, "joint '", j->name,
                             "' must rotate about the world y axis in the reference posture, "
                             "its axis is (",
                             a.x(), ", ", a.y(), ", ", a.z(), ")");
      if (axis.y() * a.y() < 0.0)
        throwInvalidArgument(where, "joints '", pair[0]->name, "' and '", pair[1]->name,
                             "' have opposite axes");
      axis = a;
      lim.lower = std::max(lim.lower, j->limits.lower);
      lim.upper = std::min(lim.upper, j->limits.upper);
      lim.velocity = std::min(lim.velocity, j->limits.velocity);
      lim.effort += j->limits.effort;
    }
    origin[k + 1].y() = 0.0;
    BlueprintBody b;
    b.name = names[k + 1];
    b.parent = static_cast<Index>(k);
    b.mobilizer = BlueprintBody::Mobilizer::Pin;
    Eigen::Isometry3d axisFrame = Eigen::Isometry3d::Identity();
    axisFrame.linear() = detail::rotationZTo(Eigen::Vector3d(0.0, axis.y() > 0 ? 1.0 : -1.0, 0.0));
    b.parentFrame = Eigen::Translation3d(origin[k + 1] - origin[k]) * axisFrame;
    b.bodyFrame = axisFrame;
    if (k == 0) {
      BlueprintBody t;
      t.name = names[0];
      t.mobilizer = BlueprintBody::Mobilizer::Planar;
      Eigen::Isometry3d planar = Eigen::Isometry3d::Identity();
      // Planar frame: x = world z, y = world x, z = world y (pitch axis).
      planar.linear() << 0, 1, 0, 0, 0, 1, 1, 0, 0;
      t.parentFrame = planar;
      t.bodyFrame = planar;
      bp.bodies.push_back(t);
    }
    bp.bodies.push_back(b);
    bp.servos.push_back({opt.joints[k], static_cast<Index>(k + 1), lim, 2.0});
  }

  std::array<detail::MassAccumulator, 4> mass;
  for (const auto& l : model.links) {
    Index seg = 0;
    for (std::string_view at = l.name; const Joint* j = model.parentJoint(at); at = j->parent) {
      for (std::size_t k = 0; k < 3 && seg == 0; ++k)
        if (detail::endsWith(j->name, opt.joints[k])) seg = static_cast<Index>(k + 1);
      if (seg != 0) break;
    }
    const Eigen::Isometry3d pose =
        Eigen::Translation3d(-origin[static_cast<std::size_t>(seg)]) * poseOf(l.name);
    if (l.inertial)
      mass[static_cast<std::size_t>(seg)].add(
          l.inertial->mass, pose * l.inertial->origin.transform(), l.inertial->inertia);
    for (const auto& c : l.collisions) {
      if (c.type != CollisionShape::Type::Sphere) continue;
      Eigen::Vector3d st = pose * c.origin.xyz;
      st.y() = 0.0;
      bool merged = false;
      for (auto& s : bp.spheres)
        if (s.body == seg && (s.station - st).norm() < 1e-9 &&
            std::abs(s.radius - c.radius) < 1e-12) {
          s.multiplicity += 1.0;
          merged = true;
        }
      if (!merged) bp.spheres.push_back({seg, st, c.radius, 1.0});
    }
    bp.frames.push_back({l.name, seg, pose});
  }
  for (std::size_t k = 0; k < 4; ++k) {
    mass[k].writeTo(bp.bodies[k]);
    if (!(bp.bodies[k].mass > 0.0))
      throwInvalidArgument(where, "segment '", names[k], "' has no mass");
  }
  return bp;
}

/// What the stand-up learner observes after each control step.
struct SagittalObservation {
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();  ///< hip pitch, knee, ankle pitch, rad
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();   ///< rad/s
  double trunkPitch = 0.0;                           ///< rad, forward lean > 0
  double trunkPitchRate = 0.0;                       ///< rad/s
  double chestHeight = 0.0;                          ///< IMU frame above the floor, m
  Eigen::Vector2d hip = Eigen::Vector2d::Zero();     ///< hip joint (x, z) in the world, m
  bool feetOnFloor = false;
  bool onSeat = false;        ///< any sphere on the seat
  bool otherOnFloor = false;  ///< a trunk, thigh or shank sphere touches the floor (fallen)
};

struct SagittalHumanoidOptions {
  PlantOptions plant = defaultPlantOptions();
  SagittalModelOptions model;
  /// Seated start: hip pitch, knee, ankle pitch, rad (models/hoap1/chair.urdf:
  /// thighs horizontal, knee 110 deg, feet drawn back 20 deg).
  Eigen::Vector3d initialAngles{-std::numbers::pi / 2, 110.0 * std::numbers::pi / 180.0,
                                -20.0 * std::numbers::pi / 180.0};
  double initialTrunkPitch = 0.0;  ///< rad
  /// Start x of the hip centre in the chair frame, m (the base height is
  /// found so that the soles and thighs rest on floor and seat).
  double initialHipX = -0.087;
  std::string imuFrame = "chest_imu";
  std::vector<std::string> pressureSensors{"r_fsr_1", "r_fsr_2", "r_fsr_3", "r_fsr_4",
                                           "l_fsr_1", "l_fsr_2", "l_fsr_3", "l_fsr_4"};
  double initialPenetration = 3e-4;  ///< m
  /// Added to initialAngles for the servo targets held while settling (rad;
  /// zero: hold the initial posture). A knee target flexed past the posture
  /// presses a seated robot onto the seat when stiff servos would hold it
  /// just above it.
  Eigen::Vector3d settleTargetOffset = Eigen::Vector3d::Zero();

  /// Lumped-pair gains (docs/simulation.md): kp 40/40/30,
  /// kd 1/1/0.5; the seat of models/hoap1/chair.urdf (top at 0.108 m,
  /// x in [-0.15, 0], y in [-0.065, 0.065], chair frame = world);
  /// armature 2.5e-3 kg m^2 per motor (5e-3 per lumped pair), SE-Euler2
  /// accuracy 3e-2 and targets ramped over the control period, the speed
  /// levers of docs/simulation.md, "Speed".
  [[nodiscard]] static PlantOptions defaultPlantOptions() {
    PlantOptions o;
    o.armature = 2.5e-3;
    o.accuracy = 3e-2;
    o.rampTargets = true;
    o.defaultGains = {40.0, 1.0};
    o.gains = {{"ankle_pitch", {30.0, 0.5}}};
    o.chair.present = true;
    o.chair.height = 0.108;
    o.chair.xMin = -0.150;
    o.chair.xMax = 0.0;
    o.chair.yMin = -0.065;
    o.chair.yMax = 0.065;
    return o;
  }
};

class SagittalHumanoid : public PlantCore {
 public:
  explicit SagittalHumanoid(const RobotModel& model, SagittalHumanoidOptions options = {})
      : PlantCore(makeSagittalBlueprint(model, options.model), options.plant),
        sopt_(std::move(options)) {
    for (Index i = 0; i < 3; ++i) setAngle(i, sopt_.initialAngles[i]);
    setPlanarBase(sopt_.initialTrunkPitch, sopt_.initialHipX, 0.0);
    const auto feet = static_cast<Index>(SagittalSegment::Feet);
    const auto thighs = static_cast<Index>(SagittalSegment::Thighs);
    double z = -lowestSpherePoint(feet);
    if (PlantCore::options().chair.present)
      z = std::max(z, PlantCore::options().chair.height - lowestSpherePoint(thighs));
    setPlanarBase(sopt_.initialTrunkPitch, sopt_.initialHipX, z - sopt_.initialPenetration);
    (void)frame(sopt_.imuFrame);
    if (!sopt_.pressureSensors.empty()) setPressureSensors(sopt_.pressureSensors);
    settle(Eigen::VectorXd(sopt_.initialAngles + sopt_.settleTargetOffset));
  }

  /// One control step toward the given hip, knee and ankle targets (rad).
  /// A non-finite or out-of-range target is rejected before integration
  /// (time and state unchanged).
  HardwareStatus step(const Eigen::Vector3d& targets) {
    HardwareStatus s = setTargets(targets);
    return s ? advance() : s;
  }
  using PlantCore::step;

  [[nodiscard]] SagittalObservation observe() const {
    SagittalObservation o;
    jointAngles(buffer_);
    o.angles = buffer_;
    jointRates(buffer_);
    o.rates = buffer_;
    const ImuReading r = imu(sopt_.imuFrame);
    o.trunkPitch = r.pitch;
    o.trunkPitchRate = r.pitchRate;
    o.chestHeight = r.position.z();
    const Eigen::Vector3d hip = bodyPose(static_cast<Index>(SagittalSegment::Thighs)).translation();
    o.hip = Eigen::Vector2d(hip.x(), hip.z());
    for (const auto& c : contacts()) {
      const Index b = sphereBody(c.sphere);
      if (c.surface == PenaltyContactForce::Surface::Seat)
        o.onSeat = true;
      else if (b == static_cast<Index>(SagittalSegment::Feet))
        o.feetOnFloor = true;
      else
        o.otherOnFloor = true;
    }
    return o;
  }

  [[nodiscard]] const SagittalHumanoidOptions& sagittalOptions() const noexcept { return sopt_; }

 private:
  SagittalHumanoidOptions sopt_;
  mutable Eigen::VectorXd buffer_;
};

static_assert(JointHardware<SagittalHumanoid>, "SagittalHumanoid must satisfy JointHardware");

}  // namespace aegsbfn
