// aegsbfn/simbody/humanoid_plant.hpp - HumanoidPlant, the 3-D floating-base
// Simbody plant of a URDF robot (the HOAP-1 for the stamping task), and
// makeFloatingBaseBlueprint, which turns a RobotModel into its multibody
// tree. No paper equation; it is the plant the stamping task steps.
//
// Tree: the root link gets a Free mobilizer; each revolute joint a Pin (its
// URDF axis becomes the pin's z); links hung on fixed joints are merged into
// their parent body (mass properties added) and kept as named frames
// (chest_imu, soles, FSRs). Collision spheres become contact spheres; URDF
// collision boxes are not used for contact (HOAP-1's URDF has none).
// Servos: one per revolute joint, in URDF order (PlantCore, JointServoForce).
// Start: the given posture, base lowered until the soles carry the robot,
// then options.plant.settleTime of holding it; that settled State is the
// reset point.
//
// Thread safety: one thread per object.
#pragma once

#include <algorithm>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/simbody/plant_blueprint.hpp"
#include "aegsbfn/simbody/plant_core.hpp"
#include "aegsbfn/simbody/plant_options.hpp"

namespace aegsbfn {

/// A joint angle by name (rad).
struct NamedAngle {
  std::string joint;
  double angle = 0.0;
};

namespace detail {

/// The root link of a model: the one link that is no joint's child.
[[nodiscard]] inline const Link& rootLink(const RobotModel& m, std::string_view where) {
  const Link* root = nullptr;
  for (const auto& l : m.links)
    if (m.parentJoint(l.name) == nullptr) {
      if (root != nullptr)
        throwInvalidArgument(where, "links '", root->name, "' and '", l.name,
                             "' both have no parent joint; expected one root");
      root = &l;
    }
  if (root == nullptr) throwInvalidArgument(where, "model '", m.name, "' has no root link");
  return *root;
}

/// The joints in breadth-first order from the root (parents before children).
[[nodiscard]] inline std::vector<const Joint*> jointsTopDown(const RobotModel& m,
                                                             const std::string& root) {
  std::vector<const Joint*> order;
  std::vector<std::string> frontier{root};
  for (std::size_t k = 0; k < frontier.size(); ++k)
    for (const auto& j : m.joints)
      if (j.parent == frontier[k]) {
        order.push_back(&j);
        frontier.push_back(j.child);
      }
  return order;
}

}  // namespace detail

/// The floating-base multibody tree of a RobotModel (see the file comment).
/// Throws std::invalid_argument naming the link or joint when the model has
/// no unique root, a moving body without mass, or a zero joint axis.
[[nodiscard]] inline PlantBlueprint makeFloatingBaseBlueprint(const RobotModel& model) {
  constexpr std::string_view where = "makeFloatingBaseBlueprint";
  const Link& root = detail::rootLink(model, where);
  PlantBlueprint bp;
  std::vector<detail::MassAccumulator> mass;
  std::vector<std::pair<std::string, std::pair<Index, Eigen::Isometry3d>>> placed;
  const auto placement = [&](const std::string& link) -> std::pair<Index, Eigen::Isometry3d> {
    for (const auto& p : placed)
      if (p.first == link) return p.second;
    throwInvalidArgument(where, "link '", link, "' is not connected to the root");
  };
  BlueprintBody base;
  base.name = root.name;
  base.mobilizer = BlueprintBody::Mobilizer::Free;
  bp.bodies.push_back(base);
  mass.emplace_back();
  placed.push_back({root.name, {0, Eigen::Isometry3d::Identity()}});

  const auto topDown = detail::jointsTopDown(model, root.name);
  if (topDown.size() != model.joints.size())
    throwInvalidArgument(where, "model '", model.name, "': ", model.joints.size() - topDown.size(),
                         " joint(s) are not connected to the root link '", root.name, "'");
  std::vector<std::pair<std::size_t, BlueprintServo>> servos;
  for (const Joint* j : topDown) {
    const auto [pBody, pPose] = placement(j->parent);
    if (j->type == Joint::Type::Fixed) {
      placed.push_back({j->child, {pBody, pPose * j->origin.transform()}});
      continue;
    }
    if (!(j->axis.norm() > 1e-9))
      throwInvalidArgument(where, "joint '", j->name, "' has a zero axis");
    Eigen::Isometry3d axisFrame = Eigen::Isometry3d::Identity();
    axisFrame.linear() = detail::rotationZTo(j->axis);
    BlueprintBody b;
    b.name = j->child;
    b.parent = pBody;
    b.mobilizer = BlueprintBody::Mobilizer::Pin;
    b.parentFrame = pPose * j->origin.transform() * axisFrame;
    b.bodyFrame = axisFrame;
    const auto index = static_cast<Index>(bp.bodies.size());
    bp.bodies.push_back(b);
    mass.emplace_back();
    placed.push_back({j->child, {index, Eigen::Isometry3d::Identity()}});
    const auto urdfOrder = static_cast<std::size_t>(j - model.joints.data());
    servos.push_back({urdfOrder, BlueprintServo{j->name, index, j->limits}});
  }
  std::sort(servos.begin(), servos.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& s : servos) bp.servos.push_back(std::move(s.second));

  for (const auto& l : model.links) {
    const auto [body, pose] = placement(l.name);
    if (l.inertial)
      mass[static_cast<std::size_t>(body)].add(
          l.inertial->mass, pose * l.inertial->origin.transform(), l.inertial->inertia);
    for (const auto& c : l.collisions)
      if (c.type == CollisionShape::Type::Sphere)
        bp.spheres.push_back({body, pose * c.origin.xyz, c.radius, 1.0});
    bp.frames.push_back({l.name, body, pose});
  }
  for (std::size_t i = 0; i < bp.bodies.size(); ++i) {
    mass[i].writeTo(bp.bodies[i]);
    if (!(bp.bodies[i].mass > 0.0))
      throwInvalidArgument(where, "link '", bp.bodies[i].name,
                           "' moves on its own joint but it and its fixed children have no mass");
  }
  return bp;
}

struct HumanoidPlantOptions {
  PlantOptions plant = defaultPlantOptions();
  /// Start posture; joints not listed start at 0. Default: HOAP-1 standing
  /// straight with the arms hanging.
  std::vector<NamedAngle> posture{{"r_shoulder_pitch", std::numbers::pi / 2},
                                  {"l_shoulder_pitch", std::numbers::pi / 2}};
  std::string imuFrame = "chest_imu";
  /// Four frames per sole (any order within a sole); empty: no pressure sensing.
  std::vector<std::string> pressureSensors{"r_fsr_1", "r_fsr_2", "r_fsr_3", "r_fsr_4",
                                           "l_fsr_1", "l_fsr_2", "l_fsr_3", "l_fsr_4"};
  /// Static penetration of the soles at the start, m (the settle removes the rest).
  double initialPenetration = 3e-4;
  /// If set, the base starts at this height (m) instead of on the soles.
  std::optional<double> initialBaseHeight;

  /// 3-D HOAP-1 gains: legs kp 60, kd 0.3 (with the probe's kp 20 the three
  /// pitch joints in series are softer than gravity's toppling stiffness
  /// m g h = 14 N m/rad and the robot rocks on its heels); arms kp 5,
  /// kd 0.05 (docs/simulation.md); contact transition velocity 0.05 m/s;
  /// armature 2.5e-3 kg m^2 per motor and SE-Euler2 accuracy 3e-2
  /// (docs/simulation.md, "Speed").
  [[nodiscard]] static PlantOptions defaultPlantOptions() {
    PlantOptions o;
    o.defaultGains = {60.0, 0.3};
    o.armature = 2.5e-3;
    o.accuracy = 3e-2;
    o.contact.transitionVelocity = 0.05;
    for (const char* arm : {"shoulder_pitch", "shoulder_roll", "upper_arm_yaw", "elbow"})
      o.gains.push_back({arm, {5.0, 0.05}});
    return o;
  }
};

class HumanoidPlant : public PlantCore {
 public:
  explicit HumanoidPlant(const RobotModel& model, HumanoidPlantOptions options = {})
      : PlantCore(makeFloatingBaseBlueprint(model), options.plant), hopt_(std::move(options)) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(numJoints());
    for (const auto& p : hopt_.posture) {
      Index k = -1;
      for (Index i = 0; i < numJoints(); ++i)
        if (jointNames()[static_cast<std::size_t>(i)] == p.joint) k = i;
      if (k < 0)
        throwInvalidArgument("HumanoidPlant", "posture names unknown joint '", p.joint, "'");
      q[k] = p.angle;
    }
    for (Index i = 0; i < numJoints(); ++i) setAngle(i, q[i]);
    setFreeBase(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
    const double z = hopt_.initialBaseHeight ? *hopt_.initialBaseHeight
                                             : -lowestSpherePoint() - hopt_.initialPenetration;
    setFreeBase(Eigen::Vector3d(0.0, 0.0, z), Eigen::Matrix3d::Identity());
    if (!hopt_.imuFrame.empty()) (void)frame(hopt_.imuFrame);
    if (!hopt_.pressureSensors.empty()) setPressureSensors(hopt_.pressureSensors);
    settle(q);
  }

  [[nodiscard]] const HumanoidPlantOptions& humanoidOptions() const noexcept { return hopt_; }

  /// Trunk attitude and rates from the IMU frame.
  [[nodiscard]] ImuReading imu() const { return PlantCore::imu(hopt_.imuFrame); }
  /// Height of the IMU frame above the floor, m.
  [[nodiscard]] double chestHeight() const { return framePose(hopt_.imuFrame).translation().z(); }

 private:
  HumanoidPlantOptions hopt_;
};

static_assert(JointHardware<HumanoidPlant>, "HumanoidPlant must satisfy JointHardware");

}  // namespace aegsbfn
