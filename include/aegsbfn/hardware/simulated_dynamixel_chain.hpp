// aegsbfn/hardware/simulated_dynamixel_chain.hpp - a simulated chain of
// Dynamixel X-series servos answering Protocol 2.0 (Ping, Read, Write, Sync
// Read, Sync Write) on the master side of a pseudo-terminal, for testing
// DynamixelBus and for aegsbfn-servo-sim (docs/hardware.md, "The simulated
// device"). No paper equation.
//
// Each servo is a first-order position servo: with torque on, its position
// moves towards the goal as x' = (goal - x) / timeConstant, integrated
// exactly over the time between requests; its velocity is x' at the time of
// the request. A ServoChainModel can replace the first-order servos (the
// joints of a simulated robot, e.g. aegsbfn-servo-sim --plant standup): the
// chain then hands it every goal written and reads its positions and
// velocities back. Time is either real time (the default) or lockstep:
// with `lockstepPeriod` > 0 the chain moves on by exactly that period after
// every Sync Write of goal positions and never by itself, so a run through
// the bus does not depend on the machine's speed. With `imuId` >= 0 the
// chain also holds a trunk IMU sub-controller at that ID (the control table
// of dynamixel::trunk_imu: Ping, Read and Sync Read), whose values come from
// the model (zero without one). Faults on request: every k-th answer with a corrupted CRC,
// one servo that never answers, answers delayed by a fixed time, one servo
// whose answers carry the alert bit (Hardware Error Status set), and
// stop(), after which the device is gone (the pseudo-terminal is closed).
// Every goal position received is checked against a window, and those
// outside are counted (unsafeGoals), so a test can count on the device side
// what reached it.
//
// Thread safety: PtyDynamixelDevice runs the chain on its own thread; the
// fault settings are atomics and may be changed from any thread; counters
// are atomics.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/dynamixel_protocol.hpp"

namespace aegsbfn::dynamixel {

struct SimulatedServoOptions {
  double timeConstant = 0.02;       ///< s, first-order servo
  std::int32_t initialTick = 2048;  ///< every servo starts here
  std::int32_t safeMinTick = 0;     ///< goals outside [safeMinTick, safeMaxTick] are counted
  std::int32_t safeMaxTick = 4095;
  double lockstepPeriod = 0.0;  ///< s; > 0: move on by this after each Sync Write of goals only
  int imuId = -1;               ///< the trunk IMU sub-controller's ID (-1: none)
};

/// The trunk IMU's fields (dynamixel::trunk_imu), SI units.
struct TrunkImuFields {
  double pitchRate = 0.0;    ///< rad/s
  double pitch = 0.0;        ///< rad, forward lean > 0
  double chestHeight = 0.0;  ///< m
};

/// The joints behind a simulated chain, in place of the first-order servos.
/// Servo indices are the chain's order (the order of its IDs). Called from
/// the chain's thread only.
class ServoChainModel {
 public:
  virtual ~ServoChainModel() = default;
  /// A goal position received for servo i, ticks (as written, unclamped).
  virtual void setGoal(std::size_t servo, std::int32_t tick) = 0;
  /// Moves the joints on by dt seconds (a model with a fixed step may keep
  /// the remainder for the next call).
  virtual void advance(double dt) = 0;
  [[nodiscard]] virtual double positionTicks(std::size_t servo) const = 0;
  [[nodiscard]] virtual double velocityTicksPerSecond(std::size_t servo) const = 0;
  /// Whether a goal for servo i is unsafe (counted in unsafeGoals, besides
  /// the goals outside [safeMinTick, safeMaxTick]).
  [[nodiscard]] virtual bool unsafeGoal(std::size_t servo, std::int32_t tick) const {
    (void)servo;
    (void)tick;
    return false;
  }
  /// The trunk state for the IMU sub-controller.
  [[nodiscard]] virtual TrunkImuFields trunk() const { return {}; }
  /// The device time, s.
  [[nodiscard]] virtual double time() const = 0;
};

/// Fault switches, settable while the device runs.
struct ChainFaults {
  std::atomic<int> corruptEvery{0};  ///< corrupt the CRC of every k-th answer (0: never)
  std::atomic<int> silentId{-1};     ///< this servo never answers
  std::atomic<int> delayMicros{0};   ///< every answer waits this long
  std::atomic<int> alertId{-1};      ///< this servo's answers carry the alert bit
  std::atomic<int> alertBits{hardware_error::overload};
};

class SimulatedDynamixelChain {
 public:
  /// @param ids   the servo IDs of the chain
  /// @param model the joints (not owned; nullptr: first-order servos)
  /// @throws std::invalid_argument when the IMU's ID is a servo's
  SimulatedDynamixelChain(std::vector<int> ids, SimulatedServoOptions options = {},
                          ServoChainModel* model = nullptr)
      : options_(options), model_(model) {
    for (const int id : ids) {
      if (id == options_.imuId)
        throw std::invalid_argument(
            concat("SimulatedDynamixelChain: the IMU's id ", id, " is also a servo's"));
      Servo s;
      s.id = static_cast<std::uint8_t>(id);
      s.position = options_.initialTick;
      s.goal = options_.initialTick;
      servos_.push_back(s);
    }
    if (model_) {
      readModel();
      for (auto& s : servos_) s.goal = static_cast<std::int32_t>(std::lround(s.position));
    }
  }

  /// Moves every servo on by dt seconds (real time: the device calls it
  /// with the time since the last call; ignored in lockstep).
  void advance(double dt) {
    if (options_.lockstepPeriod > 0.0) return;
    move(dt);
  }

  /// Answers one instruction packet: calls emit(const PacketBuffer&) per answer.
  template <class Emit>
  void handle(const Packet& in, const ChainFaults& faults, Emit&& emit) {
    ++packets_;
    const auto inst = static_cast<Instruction>(in.instruction);
    switch (inst) {
      case Instruction::Ping:
        if (isImu(in.id))
          answerImu(faults, emit, [](PacketBuilder& b) {
            b.addU16(trunk_imu::modelNumberValue);
            b.addByte(1);
          });
        else if (Servo* s = find(in.id))
          answer(*s, faults, emit, [&](PacketBuilder& b) {
            b.addU16(1020);  // model number of an XM430-W350
            b.addByte(52);   // firmware version
          });
        break;
      case Instruction::Write:
        if (Servo* s = find(in.id); s && in.paramCount >= 3) {
          writeTable(*s, in.u16(0), &in.params[2], in.paramCount - 2);
          answer(*s, faults, emit, [](PacketBuilder&) {});
        }
        break;
      case Instruction::Read:
        if (isImu(in.id) && in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          answerImu(faults, emit, [&](PacketBuilder& b) { readImuTable(addr, len, b); });
        } else if (Servo* s = find(in.id); s && in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          answer(*s, faults, emit,
                 [&](PacketBuilder& b) { readTable(*s, addr, len, hardwareError(*s, faults), b); });
        }
        break;
      case Instruction::SyncRead:
        if (in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          for (std::size_t k = 4; k < in.paramCount; ++k)
            if (isImu(in.params[k]))
              answerImu(faults, emit, [&](PacketBuilder& b) { readImuTable(addr, len, b); });
            else if (Servo* s = find(in.params[k]))
              answer(*s, faults, emit, [&](PacketBuilder& b) {
                readTable(*s, addr, len, hardwareError(*s, faults), b);
              });
        }
        break;
      case Instruction::SyncWrite:
        if (in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          for (std::size_t k = 4; k + 1 + len <= in.paramCount; k += 1u + len)
            if (Servo* s = find(in.params[k])) writeTable(*s, addr, &in.params[k + 1], len);
          if (options_.lockstepPeriod > 0.0 && addr == xseries::goalPosition && len >= 4) {
            move(options_.lockstepPeriod);
            ++lockstepSteps_;
          }
        }
        break;
      default:
        break;
    }
  }

  [[nodiscard]] double positionTicks(std::size_t servo) const { return servos_[servo].position; }
  [[nodiscard]] std::int32_t goalTicks(std::size_t servo) const { return servos_[servo].goal; }
  [[nodiscard]] bool torque(std::size_t servo) const { return servos_[servo].torque; }
  [[nodiscard]] std::size_t size() const noexcept { return servos_.size(); }
  [[nodiscard]] std::uint64_t packets() const noexcept { return packets_; }
  /// Goal positions received, one per servo per Sync Write.
  [[nodiscard]] std::uint64_t goalWrites() const noexcept { return goalWrites_; }
  [[nodiscard]] std::uint64_t unsafeGoals() const noexcept { return unsafeGoals_; }
  /// Lockstep periods run (one per Sync Write of goal positions).
  [[nodiscard]] std::uint64_t lockstepSteps() const noexcept { return lockstepSteps_; }
  /// Answers of the IMU sub-controller.
  [[nodiscard]] std::uint64_t imuReads() const noexcept { return imuReads_; }
  /// The device time, s (the model's, or the time moved by advance()).
  [[nodiscard]] double time() const noexcept { return model_ ? model_->time() : time_; }

 private:
  struct Servo {
    std::uint8_t id = 1;
    bool torque = false;
    double position = 2048.0;  // ticks
    double velocityTicksPerSecond = 0.0;
    std::int32_t goal = 2048;
  };

  [[nodiscard]] bool isImu(std::uint8_t id) const noexcept {
    return options_.imuId >= 0 && id == options_.imuId;
  }

  void move(double dt) {
    if (!(dt > 0.0)) return;
    if (model_) {
      model_->advance(dt);
      readModel();
      return;
    }
    time_ += dt;
    const double a = 1.0 - std::exp(-dt / options_.timeConstant);
    for (auto& s : servos_) {
      if (s.torque) s.position += (s.goal - s.position) * a;
      s.velocityTicksPerSecond = s.torque ? (s.goal - s.position) / options_.timeConstant : 0.0;
    }
  }

  void readModel() {
    for (std::size_t i = 0; i < servos_.size(); ++i) {
      servos_[i].position = model_->positionTicks(i);
      servos_[i].velocityTicksPerSecond = model_->velocityTicksPerSecond(i);
    }
  }

  Servo* find(std::uint8_t id) {
    for (auto& s : servos_)
      if (s.id == id) return &s;
    return nullptr;
  }

  static std::int32_t le32(const std::uint8_t* p) {
    return static_cast<std::int32_t>(std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) |
                                     (std::uint32_t(p[2]) << 16) | (std::uint32_t(p[3]) << 24));
  }

  void writeTable(Servo& s, std::uint16_t addr, const std::uint8_t* data, std::size_t len) {
    if (addr == xseries::torqueEnable && len >= 1) s.torque = data[0] != 0;
    if (addr == xseries::goalPosition && len >= 4) {
      s.goal = le32(data);
      const auto i = static_cast<std::size_t>(&s - servos_.data());
      ++goalWrites_;
      if (s.goal < options_.safeMinTick || s.goal > options_.safeMaxTick ||
          (model_ && model_->unsafeGoal(i, s.goal)))
        ++unsafeGoals_;
      if (model_) model_->setGoal(i, s.goal);
    }
  }

  // Bytes [addr, addr + len) of the control table (the fields it models).
  static std::uint8_t hardwareError(const Servo& s, const ChainFaults& faults) {
    return faults.alertId.load() == s.id ? static_cast<std::uint8_t>(faults.alertBits.load()) : 0;
  }

  void readTable(const Servo& s, std::uint16_t addr, std::uint16_t len, std::uint8_t hwError,
                 PacketBuilder& b) const {
    const auto velocityUnits = static_cast<std::int32_t>(
        std::lround(s.velocityTicksPerSecond * (2.0 * 3.14159265358979323846 / 4096.0) /
                    (0.229 * 2.0 * 3.14159265358979323846 / 60.0)));
    const auto position = static_cast<std::int32_t>(std::lround(s.position));
    for (std::uint16_t a = addr; a < addr + len; ++a) {
      std::uint8_t byte = 0;
      if (a == xseries::torqueEnable) byte = s.torque ? 1 : 0;
      if (a == xseries::hardwareErrorStatus) byte = hwError;
      const auto field = [&](std::uint16_t base, std::int32_t v) {
        if (a >= base && a < base + 4)
          byte =
              static_cast<std::uint8_t>((static_cast<std::uint32_t>(v) >> (8 * (a - base))) & 0xFF);
      };
      field(xseries::goalPosition, s.goal);
      field(xseries::presentVelocity, velocityUnits);
      field(xseries::presentPosition, position);
      b.addByte(byte);
    }
  }

  // Bytes [addr, addr + len) of the IMU sub-controller's control table.
  void readImuTable(std::uint16_t addr, std::uint16_t len, PacketBuilder& b) const {
    const TrunkImuFields f = model_ ? model_->trunk() : TrunkImuFields{};
    const auto bitsOf = [](double v) {
      return std::bit_cast<std::uint32_t>(static_cast<float>(v));
    };
    const auto millis = static_cast<std::uint32_t>(std::llround(time() * 1e3));
    for (std::uint16_t a = addr; a < addr + len; ++a) {
      std::uint32_t byte = 0;
      const auto field = [&](std::uint16_t base, std::uint32_t v, int size) {
        if (a >= base && a < base + size) byte = (v >> (8 * (a - base))) & 0xFF;
      };
      field(trunk_imu::modelNumber, trunk_imu::modelNumberValue, 2);
      field(trunk_imu::firmwareVersion, 1, 1);
      field(trunk_imu::id, static_cast<std::uint32_t>(options_.imuId), 1);
      field(trunk_imu::millis, millis, 4);
      field(trunk_imu::trunkPitchRate, bitsOf(f.pitchRate), 4);
      field(trunk_imu::trunkPitch, bitsOf(f.pitch), 4);
      field(trunk_imu::chestHeight, bitsOf(f.chestHeight), 4);
      b.addByte(static_cast<std::uint8_t>(byte));
    }
  }

  template <class Emit, class Fill>
  void answerImu(const ChainFaults& faults, Emit& emit, Fill&& fill) {
    if (faults.silentId.load() == options_.imuId) return;
    PacketBuilder b(out_);
    b.begin(static_cast<std::uint8_t>(options_.imuId), Instruction::Status);
    b.addByte(0);
    fill(b);
    b.finish();
    ++answers_;
    ++imuReads_;
    const int k = faults.corruptEvery.load();
    if (k > 0 && answers_ % static_cast<std::uint64_t>(k) == 0) corruptCrc(out_);
    emit(static_cast<const PacketBuffer&>(out_));
  }

  template <class Emit, class Fill>
  void answer(const Servo& s, const ChainFaults& faults, Emit& emit, Fill&& fill) {
    if (faults.silentId.load() == s.id) return;
    PacketBuilder b(out_);
    b.begin(s.id, Instruction::Status);
    const bool alert = faults.alertId.load() == s.id;
    b.addByte(alert ? alertBit : 0);
    fill(b);
    b.finish();
    ++answers_;
    const int k = faults.corruptEvery.load();
    if (k > 0 && answers_ % static_cast<std::uint64_t>(k) == 0) corruptCrc(out_);
    emit(static_cast<const PacketBuffer&>(out_));
  }

  SimulatedServoOptions options_;
  ServoChainModel* model_ = nullptr;
  std::vector<Servo> servos_;
  PacketBuffer out_;
  double time_ = 0.0;
  std::uint64_t packets_ = 0, answers_ = 0, goalWrites_ = 0, unsafeGoals_ = 0;
  std::uint64_t lockstepSteps_ = 0, imuReads_ = 0;
};

/// A SimulatedDynamixelChain on the master side of a pseudo-terminal, run on
/// a thread. path() is the terminal a driver opens.
class PtyDynamixelDevice {
 public:
  /// Opens the pseudo-terminal and starts answering.
  /// @throws std::runtime_error when no pseudo-terminal can be opened
  /// @param model the joints (not owned, used on the device's thread; nullptr: first-order servos)
  explicit PtyDynamixelDevice(std::vector<int> ids, SimulatedServoOptions options = {},
                              ServoChainModel* model = nullptr)
      : chain_(std::move(ids), options, model) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0)
      throw std::runtime_error(
          concat("PtyDynamixelDevice: posix_openpt failed: ", std::strerror(errno)));
    path_ = ::ptsname(master_);
    // Hold the terminal side open and raw, so that a driver that closes and
    // reopens it does not hang the line up, and nothing is echoed.
    slave_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY);
    termios t{};
    if (slave_ < 0 || ::tcgetattr(slave_, &t) != 0)
      throw std::runtime_error(concat("PtyDynamixelDevice: cannot open '", path_, "'"));
    ::cfmakeraw(&t);
    ::tcsetattr(slave_, TCSANOW, &t);
    running_ = true;
    thread_ = std::thread([this] { loop(); });
  }
  PtyDynamixelDevice(const PtyDynamixelDevice&) = delete;
  PtyDynamixelDevice& operator=(const PtyDynamixelDevice&) = delete;
  ~PtyDynamixelDevice() { stop(); }

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] ChainFaults& faults() noexcept { return faults_; }
  /// The chain; read its counters after stop() or between requests.
  [[nodiscard]] const SimulatedDynamixelChain& chain() const noexcept { return chain_; }
  [[nodiscard]] std::uint64_t bytesIn() const noexcept { return bytesIn_.load(); }
  [[nodiscard]] std::uint64_t bytesOut() const noexcept { return bytesOut_.load(); }

  /// Stops answering and closes the pseudo-terminal: the device is gone.
  void stop() {
    if (!running_.exchange(false)) return;
    if (thread_.joinable()) thread_.join();
    ::close(master_);
    ::close(slave_);
  }

 private:
  void loop() {
    PacketDecoder decoder;
    std::uint8_t buf[1024];
    auto last = std::chrono::steady_clock::now();
    const auto catchUp = [&] {
      const auto now = std::chrono::steady_clock::now();
      chain_.advance(std::chrono::duration<double>(now - last).count());
      last = now;
    };
    while (running_.load()) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 5) <= 0 || !(p.revents & POLLIN)) {
        catchUp();
        continue;
      }
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) continue;
      bytesIn_ += static_cast<std::uint64_t>(n);
      for (ssize_t i = 0; i < n; ++i) {
        if (decoder.feed(buf[i]) != DecodeResult::Packet) continue;
        catchUp();
        chain_.handle(decoder.packet(), faults_, [&](const PacketBuffer& out) {
          if (const int d = faults_.delayMicros.load(); d > 0)
            std::this_thread::sleep_for(std::chrono::microseconds(d));
          std::size_t done = 0;
          while (done < out.size) {
            const ssize_t w = ::write(master_, out.bytes.data() + done, out.size - done);
            if (w <= 0) break;
            done += static_cast<std::size_t>(w);
          }
          bytesOut_ += done;
        });
      }
    }
  }

  SimulatedDynamixelChain chain_;
  ChainFaults faults_;
  std::string path_;
  int master_ = -1, slave_ = -1;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> bytesIn_{0}, bytesOut_{0};
  std::thread thread_;
};

}  // namespace aegsbfn::dynamixel
