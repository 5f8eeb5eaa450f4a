// aegsbfn/simbody/plant_system.hpp - the build of a plant's Simbody system
// from a PlantBlueprint: bodies and mobilizers (with motor armature), the
// joint servos, penalty contact with the floor and the seat, the push force,
// gravity, the decorations the visualizer draws, and the integrator. No
// paper equation; PlantCore owns the system and steps it.
//
// Thread safety: the functions share no state; the system they fill is the
// caller's.
#pragma once

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/simbody/external_push_force.hpp"
#include "aegsbfn/simbody/joint_servo_force.hpp"
#include "aegsbfn/simbody/penalty_contact_force.hpp"
#include "aegsbfn/simbody/plant_blueprint.hpp"
#include "aegsbfn/simbody/plant_options.hpp"
#include "aegsbfn/simbody/simbody.hpp"
#include "aegsbfn/simbody/simbody_convert.hpp"

namespace aegsbfn {

/// Throws std::invalid_argument listing every problem of a blueprint.
inline void validatePlantBlueprint(const PlantBlueprint& bp) {
  ProblemList p("PlantCore: blueprint");
  if (bp.bodies.empty()) p.add("expected at least one body");
  for (std::size_t i = 0; i < bp.bodies.size(); ++i) {
    const auto& b = bp.bodies[i];
    if (b.parent >= static_cast<Index>(i) || b.parent < -1)
      p.add("body '", b.name, "' has parent index ", b.parent, " (parents must come first)");
    if (!(b.mass > 0.0 && std::isfinite(b.mass)))
      p.add("body '", b.name, "' must have a finite mass > 0, got ", b.mass);
    if ((b.mobilizer == BlueprintBody::Mobilizer::Pin) != (i > 0))
      p.add("body '", b.name, "': only the first body may (and must) have a non-Pin mobilizer");
  }
  for (const auto& s : bp.servos) {
    if (s.body <= 0 || s.body >= static_cast<Index>(bp.bodies.size()))
      p.add("servo '", s.name, "' refers to body ", s.body);
    if (!(s.limits.lower <= s.limits.upper))
      p.add("servo '", s.name, "': lower limit ", s.limits.lower, " > upper ", s.limits.upper);
    p.requirePositive(concat("effort limit of '", s.name, "'"), s.limits.effort);
    p.requirePositive(concat("velocity limit of '", s.name, "'"), s.limits.velocity);
  }
  for (const auto& s : bp.spheres) {
    if (s.body < 0 || s.body >= static_cast<Index>(bp.bodies.size()))
      p.add("a contact sphere refers to body ", s.body);
    p.requirePositive("contact sphere radius", s.radius);
  }
  p.throwIfAny();
}

/// What buildPlantSystem added to the system, for the plant to step and read.
struct PlantSystemParts {
  std::vector<SimTK::MobilizedBodyIndex> mobod;       ///< per blueprint body
  std::vector<SimTK::MobilizedBodyIndex> servoMobod;  ///< per servo (joint)
  JointServoForce* servo = nullptr;                   ///< owned by its Force::Custom
  PenaltyContactForce* contact = nullptr;             ///< owned by its Force::Custom
  ExternalPushForce* push = nullptr;                  ///< owned by its Force::Custom
  std::vector<std::string> names;                     ///< joint names, servo order
  Eigen::VectorXd lower, upper;                       ///< position limits, rad
  Eigen::VectorXd effort;                             ///< torque limits (scaled), N m
  Eigen::VectorXd maxVelocity;                        ///< rad/s
};

/// Adds the blueprint's bodies and forces to an empty system (the blueprint
/// and the options validated). Throws what Simbody throws.
inline PlantSystemParts buildPlantSystem(const PlantBlueprint& bp, const PlantOptions& options,
                                         SimTK::SimbodyMatterSubsystem& matter,
                                         SimTK::GeneralForceSubsystem& forces) {
  using namespace SimTK;
  using simbody_convert::toTransform;
  using simbody_convert::toVec3;
  PlantSystemParts parts;
  Force::UniformGravity(forces, matter, Vec3(0.0, 0.0, -options.gravity));
  parts.mobod.reserve(bp.bodies.size());
  for (std::size_t i = 0; i < bp.bodies.size(); ++i) {
    const BlueprintBody& b = bp.bodies[i];
    const Vec3 com = toVec3(b.com);
    // Armature: a thin disc about the pin axis (the M frame's z) per motor.
    ::Eigen::Matrix3d rotor = ::Eigen::Matrix3d::Zero();
    for (const auto& s : bp.servos)
      if (s.body == static_cast<Index>(i) && options.armature > 0.0) {
        const ::Eigen::Vector3d a = b.bodyFrame.linear().col(2);
        const double j = options.armature * s.motors;
        rotor +=
            j * a * a.transpose() + 0.5 * j * (::Eigen::Matrix3d::Identity() - a * a.transpose());
      }
    // Inertia about the body origin (Simbody's convention).
    const ::Eigen::Matrix3d io =
        b.inertia + rotor +
        b.mass * (b.com.squaredNorm() * ::Eigen::Matrix3d::Identity() - b.com * b.com.transpose());
    Body::Rigid body(MassProperties(
        b.mass, com,
        Inertia(SymMat33(io(0, 0), io(1, 0), io(1, 1), io(2, 0), io(2, 1), io(2, 2)))));
    // The contact spheres are drawn (the visualizer shows what touches).
    for (const auto& s : bp.spheres)
      if (s.body == static_cast<Index>(i))
        body.addDecoration(Transform(toVec3(s.station)),
                           DecorativeSphere(s.radius).setColor(Orange).setOpacity(0.6));
    MobilizedBody& parent =
        b.parent < 0 ? matter.updGround()
                     : matter.updMobilizedBody(parts.mobod[static_cast<std::size_t>(b.parent)]);
    const Transform xpf = toTransform(b.parentFrame), xbm = toTransform(b.bodyFrame);
    MobilizedBodyIndex idx;
    switch (b.mobilizer) {
      case BlueprintBody::Mobilizer::Free:
        idx = MobilizedBody::Free(parent, xpf, body, xbm).getMobilizedBodyIndex();
        break;
      case BlueprintBody::Mobilizer::Planar:
        idx = MobilizedBody::Planar(parent, xpf, body, xbm).getMobilizedBodyIndex();
        break;
      case BlueprintBody::Mobilizer::Pin:
        idx = MobilizedBody::Pin(parent, xpf, body, xbm).getMobilizedBodyIndex();
        break;
    }
    parts.mobod.push_back(idx);
  }
  if (options.chair.present) {
    const ChairSeat& c = options.chair;
    matter.Ground().updBody().addDecoration(
        Transform(Vec3(0.5 * (c.xMin + c.xMax), 0.5 * (c.yMin + c.yMax), 0.5 * c.height)),
        DecorativeBrick(Vec3(0.5 * (c.xMax - c.xMin), 0.5 * (c.yMax - c.yMin), 0.5 * c.height))
            .setColor(Gray));
  }

  const auto n = static_cast<Index>(bp.servos.size());
  parts.lower.resize(n);
  parts.upper.resize(n);
  parts.effort.resize(n);
  parts.maxVelocity.resize(n);
  std::vector<JointServoForce::Joint> joints;
  SimTK::Vector initialTargets(static_cast<int>(n), 0.0);
  for (Index i = 0; i < n; ++i) {
    const BlueprintServo& s = bp.servos[static_cast<std::size_t>(i)];
    const ServoGains g = options.gainsFor(s.name);
    parts.names.push_back(s.name);
    parts.lower[i] = s.limits.lower;
    parts.upper[i] = s.limits.upper;
    parts.effort[i] = s.limits.effort * options.effortScale;
    parts.maxVelocity[i] = s.limits.velocity;
    joints.push_back({parts.mobod[static_cast<std::size_t>(s.body)], g.kp, g.kd, parts.effort[i],
                      s.limits.velocity});
    parts.servoMobod.push_back(parts.mobod[static_cast<std::size_t>(s.body)]);
  }
  parts.servo = new JointServoForce(forces, matter, std::move(joints), initialTargets,
                                    options.rampTargets ? options.controlStep : 0.0);
  Force::Custom(forces, parts.servo);  // the force owns the implementation

  std::vector<PenaltyContactForce::Sphere> spheres;
  for (const auto& s : bp.spheres)
    spheres.push_back({parts.mobod[static_cast<std::size_t>(s.body)], toVec3(s.station), s.radius,
                       s.multiplicity});
  parts.contact =
      new PenaltyContactForce(matter, std::move(spheres), options.contact, options.chair);
  Force::Custom(forces, parts.contact);
  parts.push = new ExternalPushForce(forces, matter);
  Force::Custom(forces, parts.push);
  return parts;
}

/// The integrator the options name, on a system whose topology is realized.
[[nodiscard]] inline std::unique_ptr<SimTK::Integrator> makePlantIntegrator(
    const SimTK::MultibodySystem& system, const PlantOptions& options) {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (options.integrator) {
    case PlantIntegrator::SemiExplicitEuler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
      break;
    case PlantIntegrator::RungeKuttaMerson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
      break;
    case PlantIntegrator::RungeKutta3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
      break;
  }
  integ->setAccuracy(options.accuracy);
  return integ;
}

}  // namespace aegsbfn
