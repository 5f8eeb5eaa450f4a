// aegsbfn/simbody/joint_servo_force.hpp - JointServoForce, the PD position
// servos of a plant's pin joints as one Simbody Force::Custom. No paper
// equation; the servo stands in for the robot's joint controller that turns
// the policy's target angles into torques.
//
// Per joint i: u_des = clamp(kp/kd (q_t - q) + u_t, -v_max, v_max) and
// tau = clamp(kd (u_des - u) + tau_ff, -effort, effort). While no limit is
// active that is the PD law kp (q_t - q) - kd (u - u_t) + tau_ff; the inner
// clamp makes the servo stop driving a joint that already moves at its URDF
// velocity limit (it then only brakes), the outer one is the URDF effort
// limit. The command (q_t, u_t, tau_ff) lives in a discrete state variable
// that invalidates Stage::Dynamics, so a State copy carries it and the
// integrator sees a change after reinitialize(Stage::Dynamics).
//
// Thread safety: the object is immutable after construction; States are not
// shared between threads.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn {

class JointServoForce : public SimTK::Force::Custom::Implementation {
 public:
  struct Joint {
    SimTK::MobilizedBodyIndex body;  ///< a Pin body; its only coordinate is servoed
    double kp = 0.0;                 ///< N m / rad
    double kd = 1.0;                 ///< N m s / rad, > 0
    double effort = 0.0;             ///< N m
    double maxVelocity = 0.0;        ///< rad / s
  };

  /// @param initialTargets target angles of the default State, rad (one per joint)
  /// @param ramp > 0: a new target is approached linearly over this many
  ///        seconds from the previous one (see beginRamp); 0: targets jump
  JointServoForce(const SimTK::GeneralForceSubsystem& forces,
                  const SimTK::SimbodyMatterSubsystem& matter, std::vector<Joint> joints,
                  const SimTK::Vector& initialTargets, double ramp = 0.0)
      : forces_(forces), matter_(matter), joints_(std::move(joints)), ramp_(ramp) {
    const int n = size();
    initial_.resize(4 * n + 1);
    initial_ = 0.0;
    for (int i = 0; i < n; ++i) initial_[i] = initial_[3 * n + i] = initialTargets[i];
    initial_[4 * n] = -1e300;  // no ramp in progress
  }

  /// Before a new command is written into `c` at time t: the current target
  /// angles become the ramp's start (state layout [q_t, u_t, tau_ff, q_start, t_start]).
  void beginRamp(SimTK::Vector& c, double t) const {
    const int n = size();
    for (int i = 0; i < n; ++i) c[3 * n + i] = c[i];
    c[4 * n] = t;
  }

  [[nodiscard]] int size() const noexcept { return static_cast<int>(joints_.size()); }
  [[nodiscard]] const Joint& joint(int i) const { return joints_[static_cast<std::size_t>(i)]; }

  /// The command [q_t (n), u_t (n), tau_ff (n)] stored in the State.
  [[nodiscard]] const SimTK::Vector& command(const SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::downcast(forces_.getDiscreteVariable(s, index_));
  }
  /// Writable command; invalidates Stage::Dynamics of `s`.
  [[nodiscard]] SimTK::Vector& updCommand(SimTK::State& s) const {
    return SimTK::Value<SimTK::Vector>::updDowncast(forces_.updDiscreteVariable(s, index_));
  }

  /// Servo torque of joint i in State s (needs Stage::Velocity), N m.
  [[nodiscard]] double torque(const SimTK::State& s, int i) const {
    return torque(s, i, command(s));
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    const SimTK::Vector& c = command(s);  // one downcast per evaluation, not per joint
    for (int i = 0; i < size(); ++i)
      matter_.getMobilizedBody(joints_[static_cast<std::size_t>(i)].body)
          .applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), torque(s, i, c), mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }

  void realizeTopology(SimTK::State& s) const override {
    index_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                              new SimTK::Value<SimTK::Vector>(initial_));
  }

 private:
  [[nodiscard]] double torque(const SimTK::State& s, int i, const SimTK::Vector& c) const {
    const Joint& j = joints_[static_cast<std::size_t>(i)];
    const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(j.body);
    const double q = mb.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double u = mb.getOneU(s, SimTK::MobilizerUIndex(0));
    const int n = size();
    double target = c[i];
    if (ramp_ > 0.0) {
      const double r = std::clamp((s.getTime() - c[4 * n]) / ramp_, 0.0, 1.0);
      target = c[3 * n + i] + r * (c[i] - c[3 * n + i]);
    }
    const double uDes =
        std::clamp(j.kp / j.kd * (target - q) + c[n + i], -j.maxVelocity, j.maxVelocity);
    return std::clamp(j.kd * (uDes - u) + c[2 * n + i], -j.effort, j.effort);
  }

  const SimTK::GeneralForceSubsystem& forces_;
  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<Joint> joints_;
  double ramp_ = 0.0;
  SimTK::Vector initial_;
  mutable SimTK::DiscreteVariableIndex index_;  // set once, at realizeTopology
};

}  // namespace aegsbfn
