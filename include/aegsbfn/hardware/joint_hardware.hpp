// aegsbfn/hardware/joint_hardware.hpp - the JointHardware concept: what a
// controller needs from a set of position-controlled joints, whether they
// belong to a simulated plant (aegsbfn/simbody/humanoid_plant.hpp,
// aegsbfn/simbody/sagittal_humanoid.hpp), a mock (LoopbackJoints) or a real
// robot driver. No paper equation; the interface sits between the actor's
// output u(t) and the joints (docs/concepts.md, "JointHardware").
//
// Protocol: configure() once, activate(), then per control period read() the
// state and write() a command; deactivate() stops accepting commands. Faults
// are values (HardwareStatus), never exceptions: a driver must not throw from
// read() or write(). A rejected write leaves the device as it was.
//
// Thread safety: the types here are plain values; a JointHardware object is
// used from one thread.
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"

namespace aegsbfn {

/// Why a hardware call did not do what was asked.
enum class HardwareStatusCode {
  Ok,
  NotConfigured,       ///< configure() has not succeeded yet
  NotActive,           ///< write() before activate() or after deactivate()
  SizeMismatch,        ///< command vector length != number of joints
  NonFiniteCommand,    ///< NaN or Inf in a command entry
  OutOfRange,          ///< a target outside the joint's position (or velocity) limits
  SimulationFailure,   ///< the simulator failed (e.g. an integrator exception)
  DeviceFault,         ///< a real device reported a fault
  Held,                ///< a safety layer wrote its hold command instead of this one
  InvalidPeriod,       ///< a control period that is not finite and > 0
  Timeout,             ///< a device did not answer in time
  CommunicationError,  ///< a corrupted or malformed answer (CRC, length, framing)
};

/// The short name of a status code ("non_finite_command", ...).
[[nodiscard]] constexpr std::string_view toString(HardwareStatusCode c) noexcept {
  switch (c) {
    case HardwareStatusCode::Ok:
      return "ok";
    case HardwareStatusCode::NotConfigured:
      return "not_configured";
    case HardwareStatusCode::NotActive:
      return "not_active";
    case HardwareStatusCode::SizeMismatch:
      return "size_mismatch";
    case HardwareStatusCode::NonFiniteCommand:
      return "non_finite_command";
    case HardwareStatusCode::OutOfRange:
      return "out_of_range";
    case HardwareStatusCode::SimulationFailure:
      return "simulation_failure";
    case HardwareStatusCode::DeviceFault:
      return "device_fault";
    case HardwareStatusCode::Held:
      return "held";
    case HardwareStatusCode::InvalidPeriod:
      return "invalid_period";
    case HardwareStatusCode::Timeout:
      return "timeout";
    case HardwareStatusCode::CommunicationError:
      return "communication_error";
  }
  return "unknown";
}

/// Result of a hardware call: a code, the offending joint (or -1) and a
/// human-readable detail (empty on success, so success never allocates).
struct HardwareStatus {
  HardwareStatusCode code = HardwareStatusCode::Ok;
  Index joint = -1;
  std::string detail;

  [[nodiscard]] bool ok() const noexcept { return code == HardwareStatusCode::Ok; }
  explicit operator bool() const noexcept { return ok(); }

  [[nodiscard]] static HardwareStatus success() { return {}; }
  [[nodiscard]] static HardwareStatus failure(HardwareStatusCode c, std::string what,
                                              Index joint = -1) {
    return {c, joint, std::move(what)};
  }
};

/// Measured joint state, in the order of jointNames().
struct JointState {
  Eigen::VectorXd positions;   ///< rad
  Eigen::VectorXd velocities;  ///< rad/s
  Eigen::VectorXd efforts;     ///< N m (applied actuator torque)
  double timestamp = 0.0;      ///< s, on the device's clock
  std::uint64_t sequence = 0;  ///< increments once per completed control period

  void resize(Index n) {
    positions.setZero(n);
    velocities.setZero(n);
    efforts.setZero(n);
  }
};

/// A position command, in the order of jointNames(). The optional parts are
/// empty when unused; when given they must have one entry per joint.
struct JointCommand {
  Eigen::VectorXd positions;    ///< target angles, rad
  Eigen::VectorXd velocities;   ///< optional target rates, rad/s
  Eigen::VectorXd feedforward;  ///< optional feed-forward torques, N m
};

/// A set of position-controlled joints. See the file comment for the protocol.
template <class H>
concept JointHardware = requires(H& h, const H& ch, JointState& state,
                                 const JointCommand& command) {
  { ch.jointNames() } -> std::convertible_to<const std::vector<std::string>&>;
  { h.configure() } -> std::same_as<HardwareStatus>;
  { h.activate() } -> std::same_as<HardwareStatus>;
  { h.deactivate() } -> std::same_as<HardwareStatus>;
  { h.read(state) } -> std::same_as<HardwareStatus>;
  { h.write(command) } -> std::same_as<HardwareStatus>;
};

/// Checks a command against sizes and finiteness (and, when the limit
/// vectors are non-empty, position limits). Shared by the implementations so
/// that every device rejects the same commands with the same reasons.
/// @param lower,upper position limits per joint, rad (may be empty: no check)
[[nodiscard]] inline HardwareStatus validateJointCommand(const JointCommand& command, Index n,
                                                         const Eigen::VectorXd& lower,
                                                         const Eigen::VectorXd& upper) {
  using C = HardwareStatusCode;
  if (command.positions.size() != n)
    return HardwareStatus::failure(
        C::SizeMismatch,
        concat("expected ", n, " target positions, got ", command.positions.size()));
  if (command.velocities.size() != 0 && command.velocities.size() != n)
    return HardwareStatus::failure(
        C::SizeMismatch,
        concat("expected 0 or ", n, " target velocities, got ", command.velocities.size()));
  if (command.feedforward.size() != 0 && command.feedforward.size() != n)
    return HardwareStatus::failure(
        C::SizeMismatch,
        concat("expected 0 or ", n, " feed-forward torques, got ", command.feedforward.size()));
  const auto nonFinite = [&](const Eigen::VectorXd& v, const char* what) -> HardwareStatus {
    for (Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        return HardwareStatus::failure(C::NonFiniteCommand, concat(what, "[", i, "] is ", v[i]), i);
    return {};
  };
  if (auto s = nonFinite(command.positions, "target position"); !s) return s;
  if (auto s = nonFinite(command.velocities, "target velocity"); !s) return s;
  if (auto s = nonFinite(command.feedforward, "feed-forward torque"); !s) return s;
  if (lower.size() == n && upper.size() == n)
    for (Index i = 0; i < n; ++i)
      if (command.positions[i] < lower[i] || command.positions[i] > upper[i])
        return HardwareStatus::failure(C::OutOfRange,
                                       concat("target position[", i, "] = ", command.positions[i],
                                              " rad is outside [", lower[i], ", ", upper[i], "]"),
                                       i);
  return {};
}

}  // namespace aegsbfn
