// aegsbfn/simbody/plant_blueprint.hpp - PlantBlueprint, the Simbody-free
// description of a plant's multibody tree as PlantCore builds it: rigid
// bodies (merged URDF links) with their mobilizers, servoed pin joints,
// contact spheres and named sensor frames. The builders
// (makeFloatingBaseBlueprint, makeSagittalBlueprint) derive it from a
// RobotModel; tests may write one by hand. No paper equation.
//
// Conventions: world x forward, y left, z up; every pose is a body-frame
// placement in metres. A Pin mobilizer rotates about the z axis of its F/M
// frames; a Planar mobilizer translates along its F frame's x, y and rotates
// about its z.
//
// Thread safety: plain values.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"

namespace aegsbfn {

struct BlueprintBody {
  enum class Mobilizer { Free, Planar, Pin };
  std::string name;
  Index parent = -1;  ///< index into bodies, -1 = ground; parents come first
  Mobilizer mobilizer = Mobilizer::Pin;
  Eigen::Isometry3d parentFrame = Eigen::Isometry3d::Identity();  ///< F in parent body
  Eigen::Isometry3d bodyFrame = Eigen::Isometry3d::Identity();    ///< M in this body
  double mass = 0.0;                                              ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                  ///< m, body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2 about the COM, body axes
};

/// A servoed degree of freedom: the (only) coordinate of a Pin body.
struct BlueprintServo {
  std::string name;
  Index body = -1;
  JointLimits limits;
  /// Robot joints (motors) this servo stands for: 2 for a lumped left/right
  /// pair. PlantCore adds motors x PlantOptions::armature to the body.
  double motors = 1.0;
};

struct BlueprintSphere {
  Index body = -1;
  Eigen::Vector3d station = Eigen::Vector3d::Zero();  ///< centre, body frame, m
  double radius = 0.0;                                ///< m
  double multiplicity = 1.0;  ///< robot spheres this one stands for (lumped models)
};

struct BlueprintFrame {
  std::string name;
  Index body = -1;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< in the body frame
};

struct PlantBlueprint {
  std::vector<BlueprintBody> bodies;
  std::vector<BlueprintServo> servos;
  std::vector<BlueprintSphere> spheres;
  std::vector<BlueprintFrame> frames;

  [[nodiscard]] Index findBody(const std::string& n) const {
    for (std::size_t i = 0; i < bodies.size(); ++i)
      if (bodies[i].name == n) return static_cast<Index>(i);
    return -1;
  }
  [[nodiscard]] const BlueprintFrame* findFrame(const std::string& n) const {
    for (const auto& f : frames)
      if (f.name == n) return &f;
    return nullptr;
  }
};

namespace detail {

/// Accumulates mass properties of parts into one body frame.
struct MassAccumulator {
  double mass = 0.0;
  Eigen::Vector3d firstMoment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertiaAboutOrigin = Eigen::Matrix3d::Zero();

  /// @param pose the part's COM frame in the body frame
  void add(double m, const Eigen::Isometry3d& pose, const Eigen::Matrix3d& inertiaAboutCom) {
    const Eigen::Matrix3d r = pose.linear();
    const Eigen::Vector3d c = pose.translation();
    mass += m;
    firstMoment += m * c;
    inertiaAboutOrigin += r * inertiaAboutCom * r.transpose() +
                          m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  }
  void writeTo(BlueprintBody& b) const {
    b.mass = mass;
    b.com = mass > 0.0 ? Eigen::Vector3d(firstMoment / mass) : Eigen::Vector3d::Zero();
    b.inertia = inertiaAboutOrigin - mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() -
                                             b.com * b.com.transpose());
  }
};

/// A rotation whose z axis is the given unit vector (for Pin frames).
[[nodiscard]] inline Eigen::Matrix3d rotationZTo(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
      .toRotationMatrix();
}

}  // namespace detail
}  // namespace aegsbfn
