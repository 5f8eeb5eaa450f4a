// aegsbfn/simbody/plant_core.hpp - PlantCore, the Simbody machinery shared
// by HumanoidPlant (3-D, floating base) and SagittalHumanoid (planar, legs
// lumped): it turns a PlantBlueprint into a MultibodySystem with joint
// servos, penalty contact and a push force, advances it one control period
// at a time, resets it to a saved settled State and reads its sensors.
// No paper equation; it is the plant behind the task's step() (DESIGN.md,
// data flow "task/plant steps dt").
//
// Control stepping (SIMBODY-NOTES.md, Pitfall 5): the command is written
// into the integrator's advanced State (a discrete variable), then
// reinitialize(Stage::Dynamics), then stepTo(t_next, t_next) until the
// advanced time is t_next, so every control instant is hit exactly and no
// interpolation or re-initialization happens in between.
//
// Failure handling (RELIABILITY.md S18): commands are validated before any
// integration (non-finite, out of range, wrong size: rejected with a reason,
// state and time unchanged). Any exception thrown by Simbody while stepping
// is caught, the State of the last control instant is restored, and a
// SimulationFailure status is returned; no SimTK exception escapes.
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
#include "aegsbfn/simbody/plant_visualizer.hpp"
#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn {

/// Trunk attitude from the IMU frame.
struct ImuReading {
  double roll = 0.0;                                   ///< rad, about world x
  double pitch = 0.0;                                  ///< rad, about world y (forward lean > 0)
  double rollRate = 0.0;                               ///< rad/s, world x
  double pitchRate = 0.0;                              ///< rad/s, world y
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();      ///< rad/s, IMU frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< IMU origin in the world, m
};

/// What each body touches after a control step.
struct ContactFlags {
  std::vector<bool> floor;  ///< per blueprint body
  std::vector<bool> seat;   ///< per blueprint body
};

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
        return HardwareStatus::failure(
            HardwareStatusCode::OutOfRange,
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
    p.station = toVec3(station);
    p.force = toVec3(force);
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
    return toIsometry(mobodOf(body).getBodyTransform(s));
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
    const Eigen::Isometry3d x = toIsometry(mb.getBodyTransform(s)) * f.pose;
    const SimTK::Vec3 w = mb.getBodyAngularVelocity(s);
    const Eigen::Vector3d omega(w[0], w[1], w[2]);
    const Eigen::Vector3d z = x.linear().col(2);
    ImuReading r;
    r.pitch = std::atan2(z.x(), z.z());
    r.roll = std::atan2(-z.y(), z.z());
    r.pitchRate = omega.y();
    r.rollRate = omega.x();
    r.gyro = x.linear().transpose() * omega;
    r.position = x.translation();
    return r;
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
  /// Throws std::invalid_argument naming a missing or misplaced frame.
  void setPressureSensors(const std::vector<std::string>& names) {
    if (names.size() % 4 != 0)
      throwInvalidArgument("PlantCore::setPressureSensors",
                           "expected a multiple of 4 sensor frames, got ", names.size());
    feet_.clear();
    for (std::size_t g = 0; g < names.size(); g += 4) {
      FootSensors fs;
      for (std::size_t k = 0; k < 4; ++k) {
        const BlueprintFrame& f = frame(names[g + k]);
        if (k == 0) fs.body = f.body;
        if (f.body != fs.body)
          throwInvalidArgument("PlantCore::setPressureSensors", "sensor frame '", names[g + k],
                               "' is not on the same body as '", names[g], "'");
        fs.xy.col(static_cast<Index>(k)) = f.pose.translation().head<2>();
      }
      fs.lo = fs.xy.rowwise().minCoeff();
      fs.hi = fs.xy.rowwise().maxCoeff();
      if (!((fs.hi - fs.lo).minCoeff() > 1e-6))
        throwInvalidArgument("PlantCore::setPressureSensors", "sensor frames '", names[g],
                             "'.. do not span a rectangle");
      feet_.push_back(fs);
    }
    for (auto& fs : feet_)
      fs.share = 1.0 / static_cast<double>(std::count_if(
                           feet_.begin(), feet_.end(), [&](const FootSensors& o) { return o.body == fs.body; }));
  }

  /// Vertical load at each pressure sensor, N (in setPressureSensors order).
  /// Each contact's vertical force on a sole body is split bilinearly over
  /// that sole's four sensors from where its contact point lies in the
  /// sensors' rectangle (clamped to it); this keeps the total and, inside
  /// the rectangle, the centre of pressure. Soles sharing a body (lumped
  /// legs) share its load equally.
  void pressures(Eigen::VectorXd& out) const {
    out.setZero(static_cast<Index>(4 * feet_.size()));
    const auto& cs = contacts();
    for (std::size_t g = 0; g < feet_.size(); ++g) {
      const FootSensors& fs = feet_[g];
      const Eigen::Isometry3d inv = bodyPose(fs.body).inverse();
      for (const auto& c : cs) {
        if (sphereBody(c.sphere) != fs.body) continue;
        const Eigen::Vector2d p =
            (inv * Eigen::Vector3d(c.point[0], c.point[1], c.point[2])).head<2>();
        const Eigen::Vector2d a =
            ((p - fs.lo).cwiseQuotient(fs.hi - fs.lo)).cwiseMax(0.0).cwiseMin(1.0);
        for (Index k = 0; k < 4; ++k) {
          const bool hx = fs.xy(0, k) > 0.5 * (fs.lo.x() + fs.hi.x());
          const bool hy = fs.xy(1, k) > 0.5 * (fs.lo.y() + fs.hi.y());
          const double w = (hx ? a.x() : 1.0 - a.x()) * (hy ? a.y() : 1.0 - a.y());
          out[static_cast<Index>(4 * g) + k] += fs.share * w * c.force[2];
        }
      }
    }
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
      : bp_(std::move(blueprint)), options_(std::move(options)), matter_(system_),
        forces_(system_) {
    options_.validate("PlantCore");
    validateBlueprint();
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
    const SimTK::Rotation rot(toMat33(r));  // orthonormalizes
    mobodOf(0).setQToFitTransform(initial_, SimTK::Transform(rot, toVec3(p)));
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
      const SimTK::Vec3 p =
          mobodOf(sp.body).findStationLocationInGround(initial_, toVec3(sp.station));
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
      const auto n = static_cast<std::uint64_t>(std::llround(options_.settleTime / options_.controlStep));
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

  [[nodiscard]] static SimTK::Vec3 toVec3(const Eigen::Vector3d& v) {
    return {v.x(), v.y(), v.z()};
  }
  [[nodiscard]] static SimTK::Mat33 toMat33(const Eigen::Matrix3d& m) {
    SimTK::Mat33 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
    return r;
  }
  [[nodiscard]] static SimTK::Transform toTransform(const Eigen::Isometry3d& x) {
    const SimTK::Rotation rot(toMat33(x.linear()));  // orthonormalizes
    return {rot, toVec3(x.translation())};
  }
  [[nodiscard]] static Eigen::Isometry3d toIsometry(const SimTK::Transform& x) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 3; ++i) {
      t.translation()[i] = x.p()[i];
      for (int j = 0; j < 3; ++j) t.linear()(i, j) = x.R()[i][j];
    }
    return t;
  }

 private:
  struct FootSensors {
    Index body = -1;
    Eigen::Matrix<double, 2, 4> xy;  // sensor positions in the body frame
    Eigen::Vector2d lo, hi;
    double share = 1.0;
  };

  void validateBlueprint() const {
    ProblemList p("PlantCore: blueprint");
    if (bp_.bodies.empty()) p.add("expected at least one body");
    for (std::size_t i = 0; i < bp_.bodies.size(); ++i) {
      const auto& b = bp_.bodies[i];
      if (b.parent >= static_cast<Index>(i) || b.parent < -1)
        p.add("body '", b.name, "' has parent index ", b.parent, " (parents must come first)");
      if (!(b.mass > 0.0 && std::isfinite(b.mass)))
        p.add("body '", b.name, "' must have a finite mass > 0, got ", b.mass);
      if ((b.mobilizer == BlueprintBody::Mobilizer::Pin) != (i > 0))
        p.add("body '", b.name, "': only the first body may (and must) have a non-Pin mobilizer");
    }
    for (const auto& s : bp_.servos) {
      if (s.body <= 0 || s.body >= static_cast<Index>(bp_.bodies.size()))
        p.add("servo '", s.name, "' refers to body ", s.body);
      if (!(s.limits.lower <= s.limits.upper))
        p.add("servo '", s.name, "': lower limit ", s.limits.lower, " > upper ", s.limits.upper);
      p.requirePositive(concat("effort limit of '", s.name, "'"), s.limits.effort);
      p.requirePositive(concat("velocity limit of '", s.name, "'"), s.limits.velocity);
    }
    for (const auto& s : bp_.spheres) {
      if (s.body < 0 || s.body >= static_cast<Index>(bp_.bodies.size()))
        p.add("a contact sphere refers to body ", s.body);
      p.requirePositive("contact sphere radius", s.radius);
    }
    p.throwIfAny();
  }

  void build() {
    using namespace SimTK;
    Force::UniformGravity(forces_, matter_, Vec3(0.0, 0.0, -options_.gravity));
    mobod_.reserve(bp_.bodies.size());
    for (std::size_t i = 0; i < bp_.bodies.size(); ++i) {
      const BlueprintBody& b = bp_.bodies[i];
      const Vec3 com = toVec3(b.com);
      // Armature: a thin disc about the pin axis (the M frame's z) per motor.
      ::Eigen::Matrix3d rotor = ::Eigen::Matrix3d::Zero();
      for (const auto& s : bp_.servos)
        if (s.body == static_cast<Index>(i) && options_.armature > 0.0) {
          const ::Eigen::Vector3d a = b.bodyFrame.linear().col(2);
          const double j = options_.armature * s.motors;
          rotor += j * a * a.transpose() +
                   0.5 * j * (::Eigen::Matrix3d::Identity() - a * a.transpose());
        }
      // Inertia about the body origin (Simbody's convention).
      const ::Eigen::Matrix3d io =
          b.inertia + rotor + b.mass * (b.com.squaredNorm() * ::Eigen::Matrix3d::Identity() -
                                b.com * b.com.transpose());
      Body::Rigid body(MassProperties(
          b.mass, com,
          Inertia(SymMat33(io(0, 0), io(1, 0), io(1, 1), io(2, 0), io(2, 1), io(2, 2)))));
      // The contact spheres are drawn (the visualizer shows what touches).
      for (const auto& s : bp_.spheres)
        if (s.body == static_cast<Index>(i))
          body.addDecoration(Transform(toVec3(s.station)),
                             DecorativeSphere(s.radius).setColor(Orange).setOpacity(0.6));
      MobilizedBody& parent =
          b.parent < 0 ? matter_.updGround()
                       : matter_.updMobilizedBody(mobod_[static_cast<std::size_t>(b.parent)]);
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
      mobod_.push_back(idx);
    }
    if (options_.chair.present) {
      const ChairSeat& c = options_.chair;
      matter_.Ground().updBody().addDecoration(
          Transform(Vec3(0.5 * (c.xMin + c.xMax), 0.5 * (c.yMin + c.yMax), 0.5 * c.height)),
          DecorativeBrick(Vec3(0.5 * (c.xMax - c.xMin), 0.5 * (c.yMax - c.yMin), 0.5 * c.height))
              .setColor(Gray));
    }

    const auto n = static_cast<Index>(bp_.servos.size());
    names_.clear();
    lower_.resize(n);
    upper_.resize(n);
    effort_.resize(n);
    maxVelocity_.resize(n);
    std::vector<JointServoForce::Joint> joints;
    SimTK::Vector initialTargets(static_cast<int>(n), 0.0);
    for (Index i = 0; i < n; ++i) {
      const BlueprintServo& s = bp_.servos[static_cast<std::size_t>(i)];
      const ServoGains g = options_.gainsFor(s.name);
      names_.push_back(s.name);
      lower_[i] = s.limits.lower;
      upper_[i] = s.limits.upper;
      effort_[i] = s.limits.effort * options_.effortScale;
      maxVelocity_[i] = s.limits.velocity;
      joints.push_back({mobod_[static_cast<std::size_t>(s.body)], g.kp, g.kd, effort_[i],
                        s.limits.velocity});
      servoMobod_.push_back(mobod_[static_cast<std::size_t>(s.body)]);
    }
    servo_ = new JointServoForce(forces_, matter_, std::move(joints), initialTargets,
                                 options_.rampTargets ? options_.controlStep : 0.0);
    Force::Custom(forces_, servo_);  // the force owns the implementation

    std::vector<PenaltyContactForce::Sphere> spheres;
    for (const auto& s : bp_.spheres)
      spheres.push_back({mobod_[static_cast<std::size_t>(s.body)], toVec3(s.station), s.radius,
                         s.multiplicity});
    contact_ = new PenaltyContactForce(matter_, std::move(spheres), options_.contact,
                                       options_.chair);
    Force::Custom(forces_, contact_);
    push_ = new ExternalPushForce(forces_, matter_);
    Force::Custom(forces_, push_);

    system_.realizeTopology();
    initial_ = system_.getDefaultState();
    system_.realizeModel(initial_);

    switch (options_.integrator) {
      case PlantIntegrator::SemiExplicitEuler2:
        integ_ = std::make_unique<SemiExplicitEuler2Integrator>(system_);
        break;
      case PlantIntegrator::RungeKuttaMerson:
        integ_ = std::make_unique<RungeKuttaMersonIntegrator>(system_);
        break;
      case PlantIntegrator::RungeKutta3:
        integ_ = std::make_unique<RungeKutta3Integrator>(system_);
        break;
    }
    integ_->setAccuracy(options_.accuracy);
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
  JointServoForce* servo_ = nullptr;       // owned by its Force::Custom
  PenaltyContactForce* contact_ = nullptr;  // owned by its Force::Custom
  ExternalPushForce* push_ = nullptr;       // owned by its Force::Custom
  std::unique_ptr<SimTK::Integrator> integ_;
  SimTK::State initial_, saved_;
  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_, effort_, maxVelocity_;
  std::vector<FootSensors> feet_;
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
