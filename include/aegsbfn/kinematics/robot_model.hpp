// aegsbfn/kinematics/robot_model.hpp - an Eigen-only description of a robot
// as a tree of links and joints (the subset of URDF this project uses).
//
// It is the hand-off between the file reader (aegsbfn/simbody/urdf_reader.hpp,
// on SimTK::Xml) and everything that needs geometry without Simbody: serial
// chains and inverse kinematics (this layer), models built by hand in tests.
// Conventions follow URDF: lengths in metres, angles in radians, a joint's
// origin is the pose of the joint frame in the parent link frame, given as
// xyz plus roll-pitch-yaw (fixed axes X, then Y, then Z), and the joint axis
// is expressed in the joint frame.
//
// Thread safety: a plain value type.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"

namespace aegsbfn {

/// A rigid placement: translation plus rotation, in metres and radians.
struct Pose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw (URDF order)

  /// The rotation R = Rz(yaw) * Ry(pitch) * Rx(roll).
  [[nodiscard]] Eigen::Matrix3d rotation() const {
    return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }

  /// The homogeneous transform parent <- child.
  [[nodiscard]] Eigen::Isometry3d transform() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotation();
    t.translation() = xyz;
    return t;
  }
};

/// Mass properties of a link, about its centre of mass.
struct Inertial {
  double mass = 0.0;                                  ///< kg
  Pose origin;                                        ///< COM frame in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2, in the COM frame
};

/// A collision primitive attached to a link.
struct CollisionShape {
  enum class Type { Sphere, Box };
  Type type = Type::Sphere;
  std::string name;                                ///< optional, from the URDF
  Pose origin;                                     ///< in the link frame
  double radius = 0.0;                             ///< m, spheres
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< m, full box extents
};

struct Link {
  std::string name;
  std::optional<Inertial> inertial;  ///< absent for frame-only links
  std::vector<CollisionShape> collisions;
};

struct JointLimits {
  double lower = 0.0;     ///< rad
  double upper = 0.0;     ///< rad
  double velocity = 0.0;  ///< rad/s
  double effort = 0.0;    ///< N m
};

struct Joint {
  enum class Type { Revolute, Fixed };
  std::string name;
  Type type = Type::Fixed;
  std::string parent;                               ///< parent link name
  std::string child;                                ///< child link name
  Pose origin;                                      ///< joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit vector, joint frame
  JointLimits limits;                               ///< revolute joints only
};

/// A robot as a tree: one root link, every other link the child of exactly
/// one joint.
struct RobotModel {
  std::string name;
  std::vector<Link> links;
  std::vector<Joint> joints;

  [[nodiscard]] const Link* findLink(std::string_view n) const {
    for (const auto& l : links)
      if (l.name == n) return &l;
    return nullptr;
  }
  [[nodiscard]] const Joint* findJoint(std::string_view n) const {
    for (const auto& j : joints)
      if (j.name == n) return &j;
    return nullptr;
  }
  /// The joint whose child is the given link, or nullptr for the root.
  [[nodiscard]] const Joint* parentJoint(std::string_view link) const {
    for (const auto& j : joints)
      if (j.child == link) return &j;
    return nullptr;
  }
  /// Total mass of all links, kg.
  [[nodiscard]] double totalMass() const {
    double m = 0.0;
    for (const auto& l : links)
      if (l.inertial) m += l.inertial->mass;
    return m;
  }
  /// The joints from `base` down to `tip`, in order (base side first).
  /// Throws std::invalid_argument if tip is not below base.
  [[nodiscard]] std::vector<const Joint*> pathBetween(std::string_view base,
                                                      std::string_view tip) const {
    std::vector<const Joint*> reversed;
    std::string_view at = tip;
    while (at != base) {
      const Joint* j = parentJoint(at);
      if (j == nullptr)
        throwInvalidArgument("RobotModel::pathBetween", "link '", tip, "' is not below link '",
                             base, "'");
      reversed.push_back(j);
      at = j->parent;
    }
    return {reversed.rbegin(), reversed.rend()};
  }
};

}  // namespace aegsbfn
