// aegsbfn/hardware/simulated_dynamixel_chain.hpp - a simulated chain of
// Dynamixel X-series servos answering Protocol 2.0 (Ping, Read, Write, Sync
// Read, Sync Write) on the master side of a pseudo-terminal, for testing
// DynamixelBus and for aegsbfn-servo-sim (docs/hardware.md, "The simulated
// device"). No paper equation.
//
// Each servo is a first-order position servo: with torque on, its position
// moves towards the goal as x' = (goal - x) / timeConstant, integrated
// exactly over the real time between requests; its velocity is x' at the
// time of the request. Faults on request: every k-th answer with a corrupted CRC,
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
  /// @param ids the servo IDs of the chain
  SimulatedDynamixelChain(std::vector<int> ids, SimulatedServoOptions options = {})
      : options_(options) {
    for (const int id : ids) {
      Servo s;
      s.id = static_cast<std::uint8_t>(id);
      s.position = options_.initialTick;
      s.goal = options_.initialTick;
      servos_.push_back(s);
    }
  }

  /// Moves every servo on by dt seconds.
  void advance(double dt) {
    if (!(dt > 0.0)) return;
    const double a = 1.0 - std::exp(-dt / options_.timeConstant);
    for (auto& s : servos_) {
      if (s.torque) s.position += (s.goal - s.position) * a;
      s.velocityTicksPerSecond = s.torque ? (s.goal - s.position) / options_.timeConstant : 0.0;
    }
  }

  /// Answers one instruction packet: calls emit(const PacketBuffer&) per answer.
  template <class Emit>
  void handle(const Packet& in, const ChainFaults& faults, Emit&& emit) {
    ++packets_;
    const auto inst = static_cast<Instruction>(in.instruction);
    switch (inst) {
      case Instruction::Ping:
        if (Servo* s = find(in.id))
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
        if (Servo* s = find(in.id); s && in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          answer(*s, faults, emit,
                 [&](PacketBuilder& b) { readTable(*s, addr, len, hardwareError(*s, faults), b); });
        }
        break;
      case Instruction::SyncRead:
        if (in.paramCount >= 4) {
          const std::uint16_t addr = in.u16(0), len = in.u16(2);
          for (std::size_t k = 4; k < in.paramCount; ++k)
            if (Servo* s = find(in.params[k]))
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

 private:
  struct Servo {
    std::uint8_t id = 1;
    bool torque = false;
    double position = 2048.0;  // ticks
    double velocityTicksPerSecond = 0.0;
    std::int32_t goal = 2048;
  };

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
      ++goalWrites_;
      if (s.goal < options_.safeMinTick || s.goal > options_.safeMaxTick) ++unsafeGoals_;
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
  std::vector<Servo> servos_;
  PacketBuffer out_;
  std::uint64_t packets_ = 0, answers_ = 0, goalWrites_ = 0, unsafeGoals_ = 0;
};

/// A SimulatedDynamixelChain on the master side of a pseudo-terminal, run on
/// a thread. path() is the terminal a driver opens.
class PtyDynamixelDevice {
 public:
  /// Opens the pseudo-terminal and starts answering.
  /// @throws std::runtime_error when no pseudo-terminal can be opened
  explicit PtyDynamixelDevice(std::vector<int> ids, SimulatedServoOptions options = {})
      : chain_(std::move(ids), options) {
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
    while (running_.load()) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 5) <= 0 || !(p.revents & POLLIN)) continue;
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) continue;
      bytesIn_ += static_cast<std::uint64_t>(n);
      for (ssize_t i = 0; i < n; ++i) {
        if (decoder.feed(buf[i]) != DecodeResult::Packet) continue;
        const auto now = std::chrono::steady_clock::now();
        chain_.advance(std::chrono::duration<double>(now - last).count());
        last = now;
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
