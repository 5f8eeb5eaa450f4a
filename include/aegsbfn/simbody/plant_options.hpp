// aegsbfn/simbody/plant_options.hpp - parameters of the Simbody humanoid
// plants (HumanoidPlant, SagittalHumanoid): control period, integrator,
// contact model, chair seat, servo gains. No paper equation; the values and
// their measured effect are in docs/simulation.md and docs/benchmarks.md.
//
// Every struct has defaults and a validate() that reports all problems in one
// std::invalid_argument. Thread safety: plain values.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"

namespace aegsbfn {

/// Which Simbody integrator advances the plant between control instants.
enum class PlantIntegrator {
  SemiExplicitEuler2,  ///< error-controlled, fastest on these models (default)
  RungeKuttaMerson,    ///< error-controlled 4th order, the "safe" alternative
  RungeKutta3,         ///< error-controlled 3rd order
};

[[nodiscard]] constexpr std::string_view toString(PlantIntegrator m) noexcept {
  switch (m) {
    case PlantIntegrator::SemiExplicitEuler2:
      return "SemiExplicitEuler2";
    case PlantIntegrator::RungeKuttaMerson:
      return "RungeKuttaMerson";
    case PlantIntegrator::RungeKutta3:
      return "RungeKutta3";
  }
  return "unknown";
}

/// Sphere-vs-plane penalty contact: Hunt-Crossley normal force
/// f_n = m k d^1.5 (1 + 1.5 c ddot) (m = how many robot spheres one model
/// sphere stands for) and Stribeck friction f_t = mu f_n step5(|v_t| / v_tr),
/// opposing the tangential velocity of the contact point.
struct ContactParams {
  double stiffness = 1e6;            ///< k, N / m^1.5
  double dissipation = 1.0;          ///< c, s / m
  double friction = 0.8;             ///< mu, dimensionless
  double transitionVelocity = 0.03;  ///< v_tr, m / s
  /// Penetration beyond which a sphere under the seat is taken to have come
  /// from the side (no force), m.
  double seatCaptureDepth = 0.03;

  void validate(ProblemList& p) const {
    p.requirePositive("contact.stiffness", stiffness);
    p.requireNonNegative("contact.dissipation", dissipation);
    p.requireNonNegative("contact.friction", friction);
    p.requirePositive("contact.transitionVelocity", transitionVelocity);
    p.requirePositive("contact.seatCaptureDepth", seatCaptureDepth);
  }
};

/// A finite horizontal seat: the top face of the chair, in world coordinates
/// (x forward, y left, z up). Spheres press on it only inside the rectangle,
/// so the robot can slide off its edge.
struct ChairSeat {
  bool present = false;
  double height = 0.108;  ///< seat-top height above the floor, m
  double xMin = -0.150;   ///< back edge, m
  double xMax = 0.0;      ///< front edge, m
  double yMin = -0.065;   ///< right edge, m
  double yMax = 0.065;    ///< left edge, m

  /// The top face of the first collision box of a chair model whose root
  /// frame is the world (models/hoap1/chair.urdf). Throws
  /// std::invalid_argument if the model has no unrotated collision box.
  [[nodiscard]] static ChairSeat fromModel(const RobotModel& chair) {
    for (const auto& l : chair.links)
      for (const auto& c : l.collisions) {
        if (c.type != CollisionShape::Type::Box) continue;
        if (c.origin.rpy.norm() > 1e-12)
          throwInvalidArgument("ChairSeat::fromModel", "box '", c.name, "' of link '", l.name,
                               "' is rotated; expected a horizontal seat");
        const Eigen::Vector3d lo = c.origin.xyz - 0.5 * c.size, hi = c.origin.xyz + 0.5 * c.size;
        return {true, hi.z(), lo.x(), hi.x(), lo.y(), hi.y()};
      }
    throwInvalidArgument("ChairSeat::fromModel", "model '", chair.name,
                         "' has no collision box to take the seat from");
  }

  void validate(ProblemList& p) const {
    if (!present) return;
    p.requirePositive("chair.height", height);
    if (!(xMin < xMax)) p.add("chair.xMin < chair.xMax expected, got ", xMin, " and ", xMax);
    if (!(yMin < yMax)) p.add("chair.yMin < chair.yMax expected, got ", yMin, " and ", yMax);
  }
};

/// PD gains of one joint servo. The servo is a position loop feeding a
/// velocity loop: u_des = clamp(kp/kd (q_target - q) + u_target, +-v_max),
/// tau = clamp(kd (u_des - u) + tau_ff, +-effort), which is kp (q_t - q) - kd u
/// while neither limit is active.
struct ServoGains {
  double kp = 20.0;  ///< N m / rad
  double kd = 0.3;   ///< N m s / rad (> 0: it also sets the velocity-loop gain)
};

/// Gains for the joints whose name ends with `suffix`; the first match wins.
struct NamedServoGains {
  std::string suffix;
  ServoGains gains;
};

struct PlantOptions {
  double controlStep = 0.01;  ///< s between read/write instants
  PlantIntegrator integrator = PlantIntegrator::SemiExplicitEuler2;
  double accuracy = 1e-2;    ///< integrator relative accuracy, in (0, 1)
  double gravity = 9.80665;  ///< m / s^2, along -z
  double settleTime = 1.0;   ///< s of constant targets before the saved reset state
  ContactParams contact;
  ChairSeat chair;
  ServoGains defaultGains;
  std::vector<NamedServoGains> gains;  ///< per-joint overrides by name suffix
  /// Multiplies every URDF effort limit (e.g. 2 for legs lumped in pairs is
  /// done by the sagittal builder itself; this is for experiments).
  double effortScale = 1.0;
  /// Reflected rotor inertia of one joint motor (armature), kg m^2: J N^2
  /// of the geared DC motor. Added to each servoed body as a thin disc about
  /// its joint axis (J along the axis, J/2 across), once per motor the servo
  /// stands for. Simbody has no joint armature, so this approximation also
  /// couples the disc to the parent's rotation (docs/simulation.md). 0 = none.
  double armature = 0.0;
  /// If true, a new target angle is approached linearly over the control
  /// period that follows it (q_t goes from the previous target to the new
  /// one), as servo firmware interpolates set-points; the servo torque is
  /// then continuous in time. Fewer integrator steps when targets move
  /// every period (docs/simulation.md, "Speed"); the target is reached one
  /// period later (on average half a period of extra lag).
  bool rampTargets = false;

  [[nodiscard]] ServoGains gainsFor(std::string_view joint) const {
    for (const auto& g : gains)
      if (joint.size() >= g.suffix.size() &&
          joint.substr(joint.size() - g.suffix.size()) == g.suffix)
        return g.gains;
    return defaultGains;
  }

  void validate(std::string_view where) const {
    ProblemList p{std::string(where)};
    p.requirePositive("controlStep", controlStep);
    if (!(accuracy > 0.0 && accuracy < 1.0))  // Simbody aborts outside (0, 1)
      p.add("accuracy must be in (0, 1), got ", accuracy);
    p.requireNonNegative("gravity", gravity);
    p.requireNonNegative("settleTime", settleTime);
    p.requirePositive("effortScale", effortScale);
    p.requireNonNegative("armature", armature);
    contact.validate(p);
    chair.validate(p);
    const auto checkGains = [&](const ServoGains& g, std::string_view name) {
      if (!(g.kp >= 0.0 && std::isfinite(g.kp)))
        p.add("kp of '", name, "' must be finite and >= 0, got ", g.kp);
      p.requirePositive(concat("kd of '", name, "'"), g.kd);
    };
    checkGains(defaultGains, "defaultGains");
    for (const auto& g : gains) checkGains(g.gains, g.suffix);
    p.throwIfAny();
  }
};

}  // namespace aegsbfn
