// aegsbfn/simbody/plant_core.hpp - PlantCore, the Simbody plant shared by
// HumanoidPlant (3-D, floating base) and SagittalHumanoid (planar, legs
// lumped): it owns the MultibodySystem built from a PlantBlueprint
// (plant_system.hpp), advances it one control period at a time, resets it to
// a saved settled State, applies pushes and reads its sensors
// (plant_sensors.hpp). No paper equation; it is the plant behind the task's
// step() (the data flow of docs/simulation.md).
//
// Control stepping (docs/simulation.md, "Stepping, reset, failures"): the
// command is written into the integrator's advanced State (a discrete
// variable), then reinitialize(Stage::Dynamics), then stepTo(t_next, t_next)
// until the advanced time is t_next, so every control instant is hit exactly
// and no interpolation or re-initialization happens in between.
//
// Failure handling: commands are validated before any integration
// (non-finite, out of range, wrong size: rejected with a reason, state and
// time unchanged). Any exception thrown by Simbody while stepping is caught,
// the State of the last control instant is restored, and a SimulationFailure
// status is returned; no SimTK exception escapes.
//
// JointHardware: jointNames/configure/activate/deactivate/read/write are
// provided here; write() stores the command and advance() integrates one
// control period (a real robot advances by itself).
//
// Thread safety: one thread per object. Not copyable or movable (Simbody
// subsystems refer to their system); hold plants by value or unique_ptr.
#pragma once

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/simbody/external_push_force.hpp"
#include "aegsbfn/simbody/joint_servo_force.hpp"
#include "aegsbfn/simbody/penalty_contact_force.hpp"
#include "aegsbfn/simbody/plant_blueprint.hpp"
#include "aegsbfn/simbody/plant_options.hpp"
#include "aegsbfn/simbody/plant_sensors.hpp"
#include "aegsbfn/simbody/plant_system.hpp"
#include "aegsbfn/simbody/plant_visualizer.hpp"
#include "aegsbfn/simbody/simbody.hpp"
#include "aegsbfn/simbody/simbody_convert.hpp"

namespace aegsbfn {

class PlantCore {
 public:
  PlantCore(const PlantCore&) = delete;
  PlantCore& operator=(const PlantCore&) = delete;
  PlantCore(PlantCore&&) = delete;
  PlantCore& operator=(PlantCore&&) = delete;
  ~PlantCore() = default;

  // ---------------------------------------------------------- JointHardware
  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept { return names_; }
  HardwareStatus configure() { return lifecycle_.configure(); }
  HardwareStatus activate() { return lifecycle_.activate(); }
  HardwareStatus deactivate() { return lifecycle_.deactivate(); }
  /// Joint angles, rates and servo torques at the current control instant.
  HardwareStatus read(JointState& out) const {
    if (HardwareStatus s = lifecycle_.requireConfigured("read()"); !s) return s;
    out.resize(numJoints());
    jointAngles(out.positions);
    jointRates(out.velocities);
    servoTorques(out.efforts);
    out.timestamp = time();
    out.sequence = steps_;
    return {};
  }
  /// Stores the command for the following advance() calls (validated first).
  HardwareStatus write(const JointCommand& command) {
    if (HardwareStatus s = lifecycle_.requireActive("write()"); !s) return s;
    return setCommand(command);
  }

  // -------------------------------------------------------------- stepping
  /// Validates and stores a command without the lifecycle checks (for
  /// learning loops). Rejected commands change nothing.
  HardwareStatus setCommand(const JointCommand& command) {
    HardwareStatus s = validateJointCommand(command, numJoints(), lower_, upper_);
    if (!s) return s;
    for (Index i = 0; i < command.velocities.size(); ++i)
      if (std::abs(command.velocities[i]) > maxVelocity_[i])
        return HardwareStatus::failure(HardwareStatusCode::OutOfRange,
                                       concat("target velocity[", i, "] = ", command.velocities[i],
                                              " rad/s exceeds the limit ", maxVelocity_[i]),
                                       i);
    const int n = static_cast<int>(numJoints());
    const SimTK::Vector& current = servo_->command(integ_->getState());
    bool same = true;
    for (int i = 0; i < n && same; ++i)
      same = current[i] == command.positions[i] &&
             current[n + i] == (command.velocities.size() ? command.velocities[i] : 0.0) &&
             current[2 * n + i] == (command.feedforward.size() ? command.feedforward[i] : 0.0);
    if (same) return s;  // re-initializing the integrator costs extra realizations
    SimTK::State& advanced = integ_->updAdvancedState();
    SimTK::Vector& c = servo_->updCommand(advanced);
    if (options_.rampTargets) servo_->beginRamp(c, advanced.getTime());
    for (int i = 0; i < n; ++i) {
      c[i] = command.positions[i];
      c[n + i] = command.velocities.size() ? command.velocities[i] : 0.0;
      c[2 * n + i] = command.feedforward.size() ? command.feedforward[i] : 0.0;
    }
    integ_->reinitialize(SimTK::Stage::Dynamics, false);
    return s;
  }

  /// Sets only the target angles (rad), keeping rates and feed-forward zero.
  template <class Derived>
  HardwareStatus setTargets(const Eigen::MatrixBase<Derived>& targets) {
    scratch_.positions = targets;
    return setCommand(scratch_);
  }

  /// Integrates one control period. On a Simbody failure the State of the
  /// last control instant is restored and SimulationFailure is returned.
  HardwareStatus advance() {
    const SimTK::State& s = integ_->getState();
    qBefore_ = s.getQ();
    uBefore_ = s.getU();
    commandBefore_ = servo_->command(s);
    const double t0 = s.getTime();
    const double tn = static_cast<double>(steps_ + 1) * options_.controlStep + timeOrigin_;
    try {
      while (integ_->getAdvancedTime() < tn - 1e-12) {
        const SimTK::Integrator::SuccessfulStepStatus st = integ_->stepTo(tn, tn);
        if (st == SimTK::Integrator::EndOfSimulation)
          return failAndRestore(t0, "integrator reported the end of the simulation");
      }
    } catch (const std::exception& e) {
      return failAndRestore(t0, e.what());
    } catch (...) {
      return failAndRestore(t0, "unknown exception");
    }
    ++steps_;
    if (viz_) viz_->report(integ_->getState());
    return {};
  }

  /// setCommand, then advance() if the command was accepted.
  HardwareStatus step(const JointCommand& command) {
    HardwareStatus s = setCommand(command);
    return s ? advance() : s;
  }

  /// Back to the saved settled State (time 0, settle-time targets, no push).
  HardwareStatus reset() {
    try {
      integ_->initialize(saved_);
    } catch (const std::exception& e) {
      return HardwareStatus::failure(HardwareStatusCode::SimulationFailure,
                                     concat("plant: reset failed: ", e.what()));
    }
    steps_ = 0;
    timeOrigin_ = saved_.getTime();
    return {};
  }

  /// Replaces the reset point by the current State (e.g. after scripting a
  /// posture); the time origin is kept.
  void saveResetState() { saved_ = integ_->getState(); }

  /// Applies a force (world frame, N) at a point (body frame, m) of a
  /// blueprint body until clearPush(); takes effect in the next advance().
  void setPush(Index body, const Eigen::Vector3d& station, const Eigen::Vector3d& force) {
    if (body < 0 || body >= numBodies())
      throwInvalidArgument("PlantCore::setPush", "body index must be in [0, ", numBodies(),
                           "), got ", body);
    ExternalPushForce::Push& p = push_->updPush(integ_->updAdvancedState());
    p.body = static_cast<int>(mobod_[static_cast<std::size_t>(body)]);
    p.station = simbody_convert::toVec3(station);
    p.force = simbody_convert::toVec3(force);
    integ_->reinitialize(SimTK::Stage::Dynamics, false);
  }
  void clearPush() {
    push_->updPush(integ_->updAdvancedState()) = ExternalPushForce::Push{};
    integ_->reinitialize(SimTK::Stage::Dynamics, false);
  }

  /// Opens the Simbody visualizer (opt-in). Returns false (and the run goes
  /// on headless) if it cannot start; see PlantVisualizer.
  bool enableVisualizer(double frameRate = 30.0) {
    viz_ = std::make_unique<PlantVisualizer>(system_, frameRate);
    if (!viz_->working()) {
      vizFailure_ = viz_->failure();
      viz_.reset();
      return false;
    }
    viz_->report(integ_->getState());
    return true;
  }
  [[nodiscard]] const std::string& visualizerFailure() const noexcept {
    return viz_ ? viz_->failure() : vizFailure_;
  }

  // --------------------------------------------------------------- sensors
  [[nodiscard]] double time() const { return integ_->getState().getTime() - timeOrigin_; }
  [[nodiscard]] std::uint64_t stepCount() const noexcept { return steps_; }
  [[nodiscard]] Index numJoints() const noexcept { return static_cast<Index>(names_.size()); }
  [[nodiscard]] Index numBodies() const noexcept { return static_cast<Index>(bp_.bodies.size()); }
  [[nodiscard]] const PlantBlueprint& blueprint() const noexcept { return bp_; }
  [[nodiscard]] const PlantOptions& options() const noexcept { return options_; }
  [[nodiscard]] const Eigen::VectorXd& lowerLimits() const noexcept { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upperLimits() const noexcept { return upper_; }
  [[nodiscard]] const Eigen::VectorXd& effortLimits() const noexcept { return effort_; }

  void jointAngles(Eigen::VectorXd& out) const {
    const SimTK::State& s = realized(SimTK::Stage::Position);
    out.resize(numJoints());
    for (Index i = 0; i < numJoints(); ++i)
      out[i] = servoBody(i).getOneQ(s, SimTK::MobilizerQIndex(0));
  }
  void jointRates(Eigen::VectorXd& out) const {
    const SimTK::State& s = realized(SimTK::Stage::Velocity);
    out.resize(numJoints());
    for (Index i = 0; i < numJoints(); ++i)
      out[i] = servoBody(i).getOneU(s, SimTK::MobilizerUIndex(0));
  }
  /// Servo torques the current State produces, N m.
  void servoTorques(Eigen::VectorXd& out) const {
    const SimTK::State& s = realized(SimTK::Stage::Velocity);
    out.resize(numJoints());
    for (Index i = 0; i < numJoints(); ++i) out[i] = servo_->torque(s, static_cast<int>(i));
  }
  /// The current target angles, rad.
  void targets(Eigen::VectorXd& out) const {
    const SimTK::Vector& c = servo_->command(integ_->getState());
    out.resize(numJoints());
    for (Index i = 0; i < numJoints(); ++i) out[i] = c[static_cast<int>(i)];
  }

  /// World pose of a blueprint body's frame.
  [[nodiscard]] Eigen::Isometry3d bodyPose(Index body) const {
    const SimTK::State& s = realized(SimTK::Stage::Position);
    return simbody_convert::toIsometry(mobodOf(body).getBodyTransform(s));
  }
  /// World pose of a named blueprint frame (throws if there is none).
  [[nodiscard]] Eigen::Isometry3d framePose(const std::string& name) const {
    const BlueprintFrame& f = frame(name);
    return bodyPose(f.body) * f.pose;
  }
  /// Base pose as x, y, z (m) and roll, pitch, yaw (rad, URDF convention).
  [[nodiscard]] Eigen::Matrix<double, 6, 1> basePose() const {
    const Eigen::Isometry3d t = bodyPose(0);
    Eigen::Matrix<double, 6, 1> out;
    out.head<3>() = t.translation();
    const Eigen::Matrix3d r = t.linear();
    out[4] = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
    out[3] = std::atan2(r(2, 1), r(2, 2));
    out[5] = std::atan2(r(1, 0), r(0, 0));
    return out;
  }

  /// Attitude of the named IMU frame.
  [[nodiscard]] ImuReading imu(const std::string& frameName) const {
    const BlueprintFrame& f = frame(frameName);
    const SimTK::State& s = realized(SimTK::Stage::Velocity);
    const SimTK::MobilizedBody& mb = mobodOf(f.body);
    const SimTK::Vec3 w = mb.getBodyAngularVelocity(s);
    return imuReading(simbody_convert::toIsometry(mb.getBodyTransform(s)) * f.pose,
                      Eigen::Vector3d(w[0], w[1], w[2]));
  }

  /// The active contacts of the current State (valid until the next call).
  [[nodiscard]] const std::vector<PenaltyContactForce::Contact>& contacts() const {
    contact_->evaluate(realized(SimTK::Stage::Velocity), contacts_);
    return contacts_;
  }
  /// Blueprint body of a contact sphere.
  [[nodiscard]] Index sphereBody(int sphere) const {
    return bp_.spheres[static_cast<std::size_t>(sphere)].body;
  }
  [[nodiscard]] ContactFlags contactFlags() const {
    ContactFlags f;
    contactFlags(f);
    return f;
  }
  void contactFlags(ContactFlags& f) const {
    f.floor.assign(static_cast<std::size_t>(numBodies()), false);
    f.seat.assign(static_cast<std::size_t>(numBodies()), false);
    for (const auto& c : contacts()) {
      const auto b = static_cast<std::size_t>(sphereBody(c.sphere));
      (c.surface == PenaltyContactForce::Surface::Floor ? f.floor : f.seat)[b] = true;
    }
  }

  /// Groups pressure-sensor frames four by four (one group per sole; the
  /// four frames of a group lie on one body at the corners of a rectangle).
  /// Throws std::invalid_argument naming a missing or misplaced frame (and
  /// then keeps the sensors it had).
  void setPressureSensors(const std::vector<std::string>& names) {
    pressureSensors_ = PressureSensorLayout(bp_, names);
  }

  /// Vertical load at each pressure sensor, N (in setPressureSensors order;
  /// PressureSensorLayout::distribute says how contacts are split).
  void pressures(Eigen::VectorXd& out) const {
    pressureSensors_.distribute(
        contacts(), [this](Index body) { return bodyPose(body); },
        [this](int sphere) { return sphereBody(sphere); }, out);
  }

  /// The Simbody objects, for extensions and tests.
  [[nodiscard]] const SimTK::MultibodySystem& system() const noexcept { return system_; }
  [[nodiscard]] const SimTK::SimbodyMatterSubsystem& matter() const noexcept { return matter_; }
  [[nodiscard]] const SimTK::State& state() const { return integ_->getState(); }
  [[nodiscard]] const SimTK::Integrator& integrator() const noexcept { return *integ_; }
  [[nodiscard]] const SimTK::MobilizedBody& mobilizedBody(Index body) const {
    return mobodOf(body);
  }

 protected:
  /// Builds the system; the derived plant then poses initialState(), calls
  /// settle(), and is ready. Throws std::invalid_argument for a bad
  /// blueprint or options, std::runtime_error if Simbody refuses it.
  PlantCore(PlantBlueprint blueprint, PlantOptions options)
      : bp_(std::move(blueprint)),
        options_(std::move(options)),
        matter_(system_),
        forces_(system_) {
    options_.validate("PlantCore");
    validatePlantBlueprint(bp_);
    try {
      build();
    } catch (const std::exception& e) {
      throw std::runtime_error(concat("PlantCore: Simbody rejected the model: ", e.what()));
    }
  }

  /// The default State after realizeModel; pose it with setAngle/setBase*.
  [[nodiscard]] SimTK::State& initialState() noexcept { return initial_; }

  void setAngle(Index joint, double q) {
    servoBody(joint).setOneQ(initial_, SimTK::MobilizerQIndex(0), q);
  }
  /// Base placement for a Free base: position (m) and rotation.
  void setFreeBase(const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
    const SimTK::Rotation rot(simbody_convert::toMat33(r));  // orthonormalizes
    mobodOf(0).setQToFitTransform(initial_, SimTK::Transform(rot, simbody_convert::toVec3(p)));
  }
  /// Base placement for a Planar base (see the sagittal blueprint).
  void setPlanarBase(double pitch, double x, double z) {
    const SimTK::MobilizedBody& mb = mobodOf(0);
    mb.setOneQ(initial_, SimTK::MobilizerQIndex(0), pitch);
    mb.setOneQ(initial_, SimTK::MobilizerQIndex(1), z);
    mb.setOneQ(initial_, SimTK::MobilizerQIndex(2), x);
  }
  /// Lowest point of all spheres in the initial State, m (to place the base).
  [[nodiscard]] double lowestSpherePoint(Index onlyBody = -1) const {
    system_.realize(initial_, SimTK::Stage::Position);
    double lo = 1e300;
    for (const auto& sp : bp_.spheres) {
      if (onlyBody >= 0 && sp.body != onlyBody) continue;
      const SimTK::Vec3 p = mobodOf(sp.body).findStationLocationInGround(
          initial_, simbody_convert::toVec3(sp.station));
      lo = std::min(lo, p[2] - sp.radius);
    }
    return lo;
  }

  /// Holds `targets` for options().settleTime from the initial State, saves
  /// the result as the reset point (time 0) and resets to it.
  void settle(const Eigen::VectorXd& targets) {
    try {
      SimTK::Vector& c = servo_->updCommand(initial_);
      for (Index i = 0; i < numJoints(); ++i) c[static_cast<int>(i)] = targets[i];
      integ_->initialize(initial_);
      timeOrigin_ = initial_.getTime();
      steps_ = 0;
      const auto n =
          static_cast<std::uint64_t>(std::llround(options_.settleTime / options_.controlStep));
      for (std::uint64_t k = 0; k < n; ++k)
        if (HardwareStatus s = advance(); !s)
          throw std::runtime_error(concat("settling failed: ", s.detail));
      saved_ = integ_->getState();
      saved_.setTime(0.0);
    } catch (const std::exception& e) {
      throw std::runtime_error(concat("PlantCore: ", e.what()));
    }
    if (HardwareStatus s = reset(); !s) throw std::runtime_error(s.detail);
  }

  [[nodiscard]] const BlueprintFrame& frame(const std::string& name) const {
    const BlueprintFrame* f = bp_.findFrame(name);
    if (f == nullptr) throwInvalidArgument("PlantCore", "no frame named '", name, "'");
    return *f;
  }

 private:
  void build() {
    PlantSystemParts parts = buildPlantSystem(bp_, options_, matter_, forces_);
    mobod_ = std::move(parts.mobod);
    servoMobod_ = std::move(parts.servoMobod);
    servo_ = parts.servo;
    contact_ = parts.contact;
    push_ = parts.push;
    names_ = std::move(parts.names);
    lower_ = std::move(parts.lower);
    upper_ = std::move(parts.upper);
    effort_ = std::move(parts.effort);
    maxVelocity_ = std::move(parts.maxVelocity);
    system_.realizeTopology();
    initial_ = system_.getDefaultState();
    system_.realizeModel(initial_);
    integ_ = makePlantIntegrator(system_, options_);
  }

  [[nodiscard]] const SimTK::MobilizedBody& mobodOf(Index body) const {
    return matter_.getMobilizedBody(mobod_[static_cast<std::size_t>(body)]);
  }
  [[nodiscard]] const SimTK::MobilizedBody& servoBody(Index joint) const {
    return matter_.getMobilizedBody(servoMobod_[static_cast<std::size_t>(joint)]);
  }
  [[nodiscard]] const SimTK::State& realized(SimTK::Stage stage) const {
    const SimTK::State& s = integ_->getState();
    if (s.getSystemStage() < stage) system_.realize(s, stage);
    return s;
  }

  HardwareStatus failAndRestore(double t0, const char* why) {
    std::string detail = concat("Simbody failed between t = ", t0 - timeOrigin_, " s and t + ",
                                options_.controlStep, " s: ", why);
    try {
      SimTK::State s = integ_->getState();
      s.setTime(t0);
      s.updQ() = qBefore_;
      s.updU() = uBefore_;
      servo_->updCommand(s) = commandBefore_;
      integ_->initialize(s);
    } catch (const std::exception& e) {
      detail += concat("; restoring the state failed too: ", e.what());
    }
    return HardwareStatus::failure(HardwareStatusCode::SimulationFailure, std::move(detail));
  }

  PlantBlueprint bp_;
  PlantOptions options_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::vector<SimTK::MobilizedBodyIndex> mobod_, servoMobod_;
  JointServoForce* servo_ = nullptr;        // owned by its Force::Custom
  PenaltyContactForce* contact_ = nullptr;  // owned by its Force::Custom
  ExternalPushForce* push_ = nullptr;       // owned by its Force::Custom
  std::unique_ptr<SimTK::Integrator> integ_;
  SimTK::State initial_, saved_;
  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_, effort_, maxVelocity_;
  PressureSensorLayout pressureSensors_;
  mutable std::vector<PenaltyContactForce::Contact> contacts_;
  SimTK::Vector qBefore_, uBefore_, commandBefore_;
  JointCommand scratch_;
  std::unique_ptr<PlantVisualizer> viz_;
  std::string vizFailure_;
  std::uint64_t steps_ = 0;
  double timeOrigin_ = 0.0;
  JointLifecycle lifecycle_{"plant"};
};

}  // namespace aegsbfn
