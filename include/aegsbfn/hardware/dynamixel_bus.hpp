// aegsbfn/hardware/dynamixel_bus.hpp - DynamixelBus<Port>, a JointHardware
// driver for a chain of ROBOTIS Dynamixel X-series servos speaking Protocol
// 2.0 (public ROBOTIS e-manual, https://emanual.robotis.com/docs/en/dxl/protocol2/),
// and the template for a user's own driver (docs/hardware.md, "Writing a
// driver"). No paper equation.
//
// configure() pings every servo; activate()/deactivate() switch torque on
// and off (Write to Torque Enable, 64); read() is one Sync Read of Present
// Velocity and Present Position (8 bytes from address 128) for all servos;
// write() is one Sync Write of Goal Position (116). Per joint a JointMapEntry
// gives the servo ID, a direction (+1/-1) and an offset:
//
//   q = direction (tick - zeroTick) radiansPerTick + offset          (rad)
//   dq/dt = direction velocityUnits radiansPerSecondPerUnit          (rad/s)
//
// with the X series' 4096 ticks per turn and 0.229 rpm per velocity unit as
// defaults. A request whose answers are missing (timeout) or corrupted (CRC)
// is retried up to `retries` times; then read() fails with Timeout or
// CommunicationError naming the first joint that did not answer. A status
// packet with the alert bit set makes read() fail with DeviceFault, giving
// the servo's Hardware Error Status bits. Faults are values, never thrown.
// A device that disappears gives DeviceFault ("device gone").
// readRegisters() reads any device on the bus (one Read, 0x02), and
// readTrunkImu() the trunk block of an IMU sub-controller
// (dynamixel::trunk_imu).
//
// Thread safety: one thread per bus.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/hardware/dynamixel_protocol.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"
#include "aegsbfn/hardware/serial_port.hpp"

namespace aegsbfn {

/// One joint of a servo chain.
struct JointMapEntry {
  std::string name;
  int id = 1;           ///< servo ID, 0..252
  int direction = 1;    ///< +1 or -1: the servo's positive sense relative to the joint's
  double offset = 0.0;  ///< joint angle at zeroTick, rad
};

struct DynamixelBusParams {
  std::vector<JointMapEntry> joints;
  std::chrono::microseconds timeout{5000};  ///< wait for each answer of a request
  int retries = 2;                          ///< extra attempts of a failed request
  double radiansPerTick = 2.0 * std::numbers::pi / 4096.0;
  std::int32_t zeroTick = 2048;
  double radiansPerSecondPerUnit = 0.229 * 2.0 * std::numbers::pi / 60.0;
  std::int32_t minTick = 0;  ///< goal positions are clamped to [minTick, maxTick]
  std::int32_t maxTick = 4095;
};

/// What the bus did, for logs and benchmarks.
struct DynamixelBusCounters {
  std::uint64_t requests = 0;  ///< requests sent (retries included)
  std::uint64_t retries = 0;
  std::uint64_t timeouts = 0;        ///< answers missing after the timeout
  std::uint64_t crcErrors = 0;       ///< answers dropped for a bad CRC
  std::uint64_t hardwareErrors = 0;  ///< answers with the alert bit
  std::uint64_t bytesSent = 0;
  std::uint64_t bytesReceived = 0;
};

template <BytePort Port = SerialPort>
class DynamixelBus {
 public:
  /// @param port   an open byte stream to the chain (moved in)
  /// @param params the joint map and bus settings (validated)
  DynamixelBus(Port port, DynamixelBusParams params)
      : port_(std::move(port)), params_(std::move(params)) {
    ProblemList problems("DynamixelBus");
    if (params_.joints.empty()) problems.add("expected at least one joint in the map");
    for (std::size_t i = 0; i < params_.joints.size(); ++i) {
      const auto& j = params_.joints[i];
      if (j.id < 0 || j.id > 252)
        problems.add("joint '", j.name, "': id must be in [0, 252], got ", j.id);
      if (j.direction != 1 && j.direction != -1)
        problems.add("joint '", j.name, "': direction must be +1 or -1, got ", j.direction);
      problems.requireFinite(concat("joint '", j.name, "' offset"), j.offset);
      for (std::size_t k = i + 1; k < params_.joints.size(); ++k) {
        if (params_.joints[k].id == j.id)
          problems.add("id ", j.id, " is used by '", j.name, "' and '", params_.joints[k].name,
                       "'");
        if (params_.joints[k].name == j.name)
          problems.add("joint name '", j.name, "' appears twice");
      }
    }
    if (params_.timeout.count() <= 0)
      problems.add("timeout must be > 0 us, got ", params_.timeout.count());
    if (params_.retries < 0) problems.add("retries must be >= 0, got ", params_.retries);
    problems.requirePositive("radiansPerTick", params_.radiansPerTick);
    problems.requirePositive("radiansPerSecondPerUnit", params_.radiansPerSecondPerUnit);
    if (params_.minTick > params_.maxTick)
      problems.add("minTick ", params_.minTick, " > maxTick ", params_.maxTick);
    problems.throwIfAny();
    for (const auto& j : params_.joints) names_.push_back(j.name);
    const auto n = static_cast<Index>(names_.size());
    state_.resize(n);
    seen_.assign(names_.size(), false);
    start_ = std::chrono::steady_clock::now();
  }

  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept { return names_; }

  /// Pings every servo.
  HardwareStatus configure() {
    for (std::size_t i = 0; i < params_.joints.size(); ++i) {
      dynamixel::PacketBuilder b(tx_);
      b.begin(id(i), dynamixel::Instruction::Ping);
      b.finish();
      if (HardwareStatus s = transactOne(i); !s) return s;
    }
    return lifecycle_.configure();
  }

  /// Switches torque on, servo by servo.
  HardwareStatus activate() {
    if (HardwareStatus s = lifecycle_.requireConfigured("DynamixelBus: activate()"); !s) return s;
    if (HardwareStatus s = setTorque(true); !s) return s;
    return lifecycle_.activate();
  }

  /// Switches torque off (the servos go limp).
  HardwareStatus deactivate() {
    lifecycle_.deactivate();
    return setTorque(false);
  }

  /// One Sync Read of velocity and position.
  HardwareStatus read(JointState& out) {
    if (HardwareStatus s = lifecycle_.requireConfigured("DynamixelBus: read()"); !s) return s;
    dynamixel::PacketBuilder b(tx_);
    b.begin(dynamixel::broadcastId, dynamixel::Instruction::SyncRead);
    b.addU16(dynamixel::xseries::presentVelocity);
    b.addU16(8);
    for (std::size_t i = 0; i < params_.joints.size(); ++i) b.addByte(id(i));
    b.finish();
    HardwareStatus s = transactAll(8);
    if (!s) return s;
    state_.timestamp =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    ++state_.sequence;
    out = state_;
    return s;
  }

  /// One Sync Write of goal positions (no answers: Sync Write has none).
  HardwareStatus write(const JointCommand& command) {
    if (HardwareStatus s = lifecycle_.requireActive("DynamixelBus: write()"); !s) return s;
    const auto n = static_cast<Index>(names_.size());
    if (HardwareStatus s = validateJointCommand(command, n, {}, {}); !s) return s;
    dynamixel::PacketBuilder b(tx_);
    b.begin(dynamixel::broadcastId, dynamixel::Instruction::SyncWrite);
    b.addU16(dynamixel::xseries::goalPosition);
    b.addU16(4);
    for (std::size_t i = 0; i < params_.joints.size(); ++i) {
      b.addByte(id(i));
      b.addI32(toTick(i, command.positions[static_cast<Index>(i)]));
    }
    b.finish();
    ++counters_.requests;
    counters_.bytesSent += tx_.size;
    if (!port_.writeAll(tx_.view()))
      return HardwareStatus::failure(HardwareStatusCode::DeviceFault,
                                     "DynamixelBus: write failed, device gone");
    return {};
  }

  /// The goal tick for joint i at angle q (rounded, clamped to [minTick, maxTick]).
  [[nodiscard]] std::int32_t toTick(std::size_t i, double q) const noexcept {
    const auto& j = params_.joints[i];
    const double t =
        std::round(j.direction * (q - j.offset) / params_.radiansPerTick) + params_.zeroTick;
    const double lo = params_.minTick, hi = params_.maxTick;
    return static_cast<std::int32_t>(t < lo ? lo : (t > hi ? hi : t));
  }
  /// The joint angle of tick t, rad.
  [[nodiscard]] double fromTick(std::size_t i, std::int32_t t) const noexcept {
    const auto& j = params_.joints[i];
    return j.direction * (t - params_.zeroTick) * params_.radiansPerTick + j.offset;
  }

  /// One Read (0x02) of out.size() bytes at `address` from device `device`
  /// (any device on the bus, e.g. an IMU sub-controller), with the bus's
  /// timeout and retries. Fills `out` only on success.
  HardwareStatus readRegisters(int device, std::uint16_t address, std::span<std::uint8_t> out) {
    if (device < 0 || device > 252 || out.empty() || out.size() > 1024)
      return HardwareStatus::failure(
          HardwareStatusCode::OutOfRange,
          concat("DynamixelBus: readRegisters(id ", device, ", ", out.size(),
                 " bytes): expected an id in [0, 252] and 1 to 1024 bytes"));
    const auto from = static_cast<std::uint8_t>(device);
    HardwareStatus last;
    for (int attempt = 0; attempt <= params_.retries; ++attempt) {
      if (attempt > 0) ++counters_.retries;
      dynamixel::PacketBuilder b(tx_);
      b.begin(from, dynamixel::Instruction::Read);
      b.addU16(address);
      b.addU16(static_cast<std::uint16_t>(out.size()));
      b.finish();
      if (HardwareStatus s = send(); !s) return s;
      const Receive r = receiveFrom(from);
      if (r == Receive::Gone) return gone();
      if (r == Receive::Ok) {
        const auto& p = decoder_.packet();
        if (p.error() != dynamixel::StatusError::None)
          return HardwareStatus::failure(
              HardwareStatusCode::DeviceFault,
              concat("DynamixelBus: id ", device, " reports ", toString(p.error())));
        if (p.paramCount < 1 + out.size()) {
          ++counters_.crcErrors;
          last = HardwareStatus::failure(HardwareStatusCode::CommunicationError,
                                         concat("DynamixelBus: short answer from id ", device));
          continue;
        }
        std::copy(p.params.begin() + 1, p.params.begin() + 1 + out.size(), out.begin());
        return {};
      }
      last = HardwareStatus::failure(
          r == Receive::Crc ? HardwareStatusCode::CommunicationError : HardwareStatusCode::Timeout,
          concat("DynamixelBus: ", r == Receive::Crc ? "corrupted answer (CRC)" : "no answer",
                 " from id ", device, " after ", params_.retries + 1, " attempts"));
    }
    return last;
  }

  [[nodiscard]] const DynamixelBusCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const DynamixelBusParams& params() const noexcept { return params_; }
  [[nodiscard]] Port& port() noexcept { return port_; }

 private:
  [[nodiscard]] std::uint8_t id(std::size_t i) const noexcept {
    return static_cast<std::uint8_t>(params_.joints[i].id);
  }
  [[nodiscard]] std::size_t indexOf(std::uint8_t servo) const noexcept {
    for (std::size_t i = 0; i < params_.joints.size(); ++i)
      if (id(i) == servo) return i;
    return params_.joints.size();
  }

  HardwareStatus setTorque(bool on) {
    for (std::size_t i = 0; i < params_.joints.size(); ++i) {
      dynamixel::PacketBuilder b(tx_);
      b.begin(id(i), dynamixel::Instruction::Write);
      b.addU16(dynamixel::xseries::torqueEnable);
      b.addByte(on ? 1 : 0);
      b.finish();
      if (HardwareStatus s = transactOne(i); !s) return s;
    }
    return {};
  }

  // Sends tx_ and waits for joint i's answer, with retries.
  HardwareStatus transactOne(std::size_t i) {
    HardwareStatus last;
    for (int attempt = 0; attempt <= params_.retries; ++attempt) {
      if (attempt > 0) ++counters_.retries;
      if (HardwareStatus s = send(); !s) return s;
      const auto r = receive(i);
      if (r == Receive::Ok) return checkAlert(i);
      if (r == Receive::Gone) return gone();
      last = failureFor(r, i);
    }
    return last;
  }

  // Sends tx_ (a Sync Read of `bytes` bytes per servo) and collects every answer.
  HardwareStatus transactAll(std::size_t bytes) {
    HardwareStatus last;
    for (int attempt = 0; attempt <= params_.retries; ++attempt) {
      if (attempt > 0) ++counters_.retries;
      if (HardwareStatus s = send(); !s) return s;
      std::fill(seen_.begin(), seen_.end(), false);
      bool failed = false;
      for (std::size_t i = 0; i < params_.joints.size() && !failed; ++i) {
        const auto r = receive(i);
        if (r == Receive::Gone) return gone();
        if (r != Receive::Ok) {
          last = failureFor(r, i);
          failed = true;
          break;
        }
        if (decoder_.packet().paramCount < 1 + bytes) {
          ++counters_.crcErrors;
          last = HardwareStatus::failure(HardwareStatusCode::CommunicationError,
                                         concat("DynamixelBus: short answer from id ", int(id(i)),
                                                " (joint '", names_[i], "')"),
                                         static_cast<Index>(i));
          failed = true;
          break;
        }
        const auto& p = decoder_.packet();
        state_.velocities[static_cast<Index>(i)] =
            params_.joints[i].direction * p.i32(1) * params_.radiansPerSecondPerUnit;
        state_.positions[static_cast<Index>(i)] = fromTick(i, p.i32(5));
        state_.efforts[static_cast<Index>(i)] = 0.0;
        if (p.alert()) return checkAlert(i);
      }
      if (!failed) return {};
    }
    return last;
  }

  HardwareStatus send() {
    port_.discardInput();
    decoder_.reset();
    rxPos_ = rxSize_ = 0;
    ++counters_.requests;
    counters_.bytesSent += tx_.size;
    if (!port_.writeAll(tx_.view())) return gone();
    return {};
  }

  enum class Receive { Ok, Timeout, Crc, Gone };

  // Waits for a valid status packet from joint i's servo (others are skipped).
  Receive receive(std::size_t i) { return receiveFrom(id(i)); }

  // Waits for a valid status packet from device `from` (others are skipped).
  Receive receiveFrom(std::uint8_t from) {
    const auto deadline = std::chrono::steady_clock::now() + params_.timeout;
    for (;;) {
      while (rxPos_ < rxSize_) {
        const auto r = decoder_.feed(rx_[rxPos_++]);
        if (r == dynamixel::DecodeResult::CrcError || r == dynamixel::DecodeResult::Malformed) {
          ++counters_.crcErrors;  // whose answer it was is unknown: retry at once
          return Receive::Crc;
        }
        if (r == dynamixel::DecodeResult::Packet &&
            decoder_.packet().instruction ==
                static_cast<std::uint8_t>(dynamixel::Instruction::Status) &&
            decoder_.packet().id == from) {
          return Receive::Ok;
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) {
        ++counters_.timeouts;
        return Receive::Timeout;
      }
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
      const std::ptrdiff_t got = port_.readSome(rx_, left);
      if (got < 0) return Receive::Gone;
      rxPos_ = 0;
      rxSize_ = static_cast<std::size_t>(got);
      counters_.bytesReceived += rxSize_;
    }
  }

  HardwareStatus failureFor(Receive r, std::size_t i) const {
    if (r == Receive::Crc)
      return HardwareStatus::failure(
          HardwareStatusCode::CommunicationError,
          concat("DynamixelBus: corrupted answer (CRC) from id ", int(id(i)), " (joint '",
                 names_[i], "') after ", params_.retries + 1, " attempts"),
          static_cast<Index>(i));
    return HardwareStatus::failure(
        HardwareStatusCode::Timeout,
        concat("DynamixelBus: no answer from id ", int(id(i)), " (joint '", names_[i], "') within ",
               params_.timeout.count(), " us, ", params_.retries + 1, " attempts"),
        static_cast<Index>(i));
  }

  HardwareStatus gone() {
    return HardwareStatus::failure(HardwareStatusCode::DeviceFault,
                                   "DynamixelBus: the device is gone (read/write failed)");
  }

  // After an answer from joint i: its processing error or alert bit, if any.
  HardwareStatus checkAlert(std::size_t i) {
    const auto& p = decoder_.packet();
    if (p.error() != dynamixel::StatusError::None)
      return HardwareStatus::failure(HardwareStatusCode::DeviceFault,
                                     concat("DynamixelBus: id ", int(id(i)), " (joint '", names_[i],
                                            "') reports ", toString(p.error())),
                                     static_cast<Index>(i));
    if (!p.alert()) return {};
    ++counters_.hardwareErrors;
    const std::uint8_t bits = readHardwareError(i);
    std::string what;
    const std::pair<std::uint8_t, const char*> names[] = {
        {dynamixel::hardware_error::inputVoltage, "input voltage"},
        {dynamixel::hardware_error::overheating, "overheating"},
        {dynamixel::hardware_error::motorEncoder, "motor encoder"},
        {dynamixel::hardware_error::electricalShock, "electrical shock"},
        {dynamixel::hardware_error::overload, "overload"}};
    for (const auto& [bit, name] : names)
      if (bits & bit) what += what.empty() ? name : concat(", ", name);
    return HardwareStatus::failure(HardwareStatusCode::DeviceFault,
                                   concat("DynamixelBus: id ", int(id(i)), " (joint '", names_[i],
                                          "') hardware error: ", what.empty() ? "unknown" : what,
                                          " (status 0x", std::hex, int(bits), ")"),
                                   static_cast<Index>(i));
  }

  std::uint8_t readHardwareError(std::size_t i) {
    dynamixel::PacketBuilder b(tx_);
    b.begin(id(i), dynamixel::Instruction::Read);
    b.addU16(dynamixel::xseries::hardwareErrorStatus);
    b.addU16(1);
    b.finish();
    if (!send()) return 0;
    if (receive(i) != Receive::Ok || decoder_.packet().paramCount < 2) return 0;
    return decoder_.packet().params[1];
  }

  Port port_;
  DynamixelBusParams params_;
  std::vector<std::string> names_;
  JointLifecycle lifecycle_{"DynamixelBus"};
  JointState state_;
  std::vector<bool> seen_;
  DynamixelBusCounters counters_;
  dynamixel::PacketBuffer tx_;
  dynamixel::PacketDecoder decoder_;
  std::array<std::uint8_t, 1024> rx_{};
  std::size_t rxPos_ = 0, rxSize_ = 0;
  std::chrono::steady_clock::time_point start_;
};

/// The trunk state read from an IMU sub-controller (dynamixel::trunk_imu).
struct TrunkImuReading {
  double pitchRate = 0.0;    ///< rad/s
  double pitch = 0.0;        ///< rad, forward lean > 0
  double chestHeight = 0.0;  ///< m
};

/// One Read of the trunk block (rate, pitch, chest height: 12 bytes at
/// trunk_imu::trunkPitchRate) from the IMU sub-controller `device`.
template <class Bus>
HardwareStatus readTrunkImu(Bus& bus, int device, TrunkImuReading& out) {
  std::array<std::uint8_t, dynamixel::trunk_imu::trunkBlockBytes> raw{};
  if (HardwareStatus s = bus.readRegisters(device, dynamixel::trunk_imu::trunkPitchRate, raw); !s)
    return s;
  const auto f32 = [&](std::size_t at) {
    const std::uint32_t v = std::uint32_t(raw[at]) | (std::uint32_t(raw[at + 1]) << 8) |
                            (std::uint32_t(raw[at + 2]) << 16) | (std::uint32_t(raw[at + 3]) << 24);
    return static_cast<double>(std::bit_cast<float>(v));
  };
  out.pitchRate = f32(0);
  out.pitch = f32(4);
  out.chestHeight = f32(8);
  return {};
}

static_assert(JointHardware<DynamixelBus<SerialPort>>, "DynamixelBus must satisfy JointHardware");

}  // namespace aegsbfn
