// Dynamixel Protocol 2.0: packets byte for byte against the examples of the
// public ROBOTIS e-manual (https://emanual.robotis.com/docs/en/dxl/protocol2/),
// byte stuffing, the decoder, and DynamixelBus against the simulated servo
// chain over a pseudo-terminal: normal traffic, corrupted CRC, a silent
// servo, slow answers, a hardware error, a device that disappears.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/dynamixel_protocol.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "aegsbfn/hardware/serial_port.hpp"
#include "aegsbfn/hardware/simulated_dynamixel_chain.hpp"
#include "test_types.hpp"

namespace dxl = aegsbfn::dynamixel;
using aegsbfn::DynamixelBus;
using aegsbfn::HardwareStatusCode;
using aegsbfn::SerialPort;

namespace {

std::vector<std::uint8_t> bytes(const dxl::PacketBuffer& p) {
  return {p.bytes.begin(), p.bytes.begin() + static_cast<std::ptrdiff_t>(p.size)};
}

// Feeds a whole packet; returns the last result.
dxl::DecodeResult feedAll(dxl::PacketDecoder& d, const std::vector<std::uint8_t>& in) {
  dxl::DecodeResult r = dxl::DecodeResult::NeedMore;
  for (const auto b : in) r = d.feed(b);
  return r;
}

aegsbfn::DynamixelBusParams twoJoints() {
  aegsbfn::DynamixelBusParams p;
  p.joints = {{"hip", 1, 1, 0.0}, {"knee", 2, -1, 0.5}};
  p.timeout = std::chrono::microseconds(50000);
  p.retries = 2;
  return p;
}

}  // namespace

TEST_CASE("Dynamixel packets equal the e-manual's examples byte for byte",
          "[hardware][dynamixel]") {
  dxl::PacketBuffer buf;
  dxl::PacketBuilder b(buf);
  // Ping ID 1.
  b.begin(1, dxl::Instruction::Ping);
  REQUIRE(b.finish());
  CHECK(bytes(buf) ==
        std::vector<std::uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E});
  // Read 4 bytes of Present Position (132) from ID 1.
  b.begin(1, dxl::Instruction::Read);
  b.addU16(132);
  b.addU16(4);
  REQUIRE(b.finish());
  CHECK(bytes(buf) == std::vector<std::uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x02,
                                                0x84, 0x00, 0x04, 0x00, 0x1D, 0x15});
  // Write Goal Position (116) = 512 to ID 1.
  b.begin(1, dxl::Instruction::Write);
  b.addU16(116);
  b.addI32(512);
  REQUIRE(b.finish());
  CHECK(bytes(buf) == std::vector<std::uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x09, 0x00, 0x03,
                                                0x74, 0x00, 0x00, 0x02, 0x00, 0x00, 0xCA, 0x89});
  // Sync Write Goal Position: ID 1 -> 150, ID 2 -> 170.
  b.begin(dxl::broadcastId, dxl::Instruction::SyncWrite);
  b.addU16(116);
  b.addU16(4);
  b.addByte(1);
  b.addI32(150);
  b.addByte(2);
  b.addI32(170);
  REQUIRE(b.finish());
  CHECK(bytes(buf) == std::vector<std::uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x11, 0x00, 0x83,
                                                0x74, 0x00, 0x04, 0x00, 0x01, 0x96, 0x00, 0x00,
                                                0x00, 0x02, 0xAA, 0x00, 0x00, 0x00, 0x82, 0x87});
  // Sync Read Present Position of IDs 1 and 2.
  b.begin(dxl::broadcastId, dxl::Instruction::SyncRead);
  b.addU16(132);
  b.addU16(4);
  b.addByte(1);
  b.addByte(2);
  REQUIRE(b.finish());
  CHECK(bytes(buf) == std::vector<std::uint8_t>{0xFF, 0xFF, 0xFD, 0x00, 0xFE, 0x09, 0x00, 0x82,
                                                0x84, 0x00, 0x04, 0x00, 0x01, 0x02, 0xCE, 0xFA});

  // Status packets of the e-manual: ping answer (model 1030, firmware 38)
  // and the Present Position answers 166 (ID 1) and 2079 (ID 2).
  dxl::PacketDecoder d;
  REQUIRE(feedAll(d, {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x07, 0x00, 0x55, 0x00, 0x06, 0x04, 0x26, 0x65,
                      0x5D}) == dxl::DecodeResult::Packet);
  CHECK(d.packet().id == 1);
  CHECK(d.packet().instruction == 0x55);
  CHECK(d.packet().error() == dxl::StatusError::None);
  CHECK(d.packet().u16(1) == 1030);
  CHECK(d.packet().params[3] == 0x26);
  REQUIRE(feedAll(d, {0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x08, 0x00, 0x55, 0x00, 0xA6, 0x00, 0x00, 0x00,
                      0x8C, 0xC0}) == dxl::DecodeResult::Packet);
  CHECK(d.packet().i32(1) == 166);
  REQUIRE(feedAll(d, {0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x08, 0x00, 0x00,
                      0xBA, 0xBE}) == dxl::DecodeResult::Packet);
  CHECK(d.packet().id == 2);
  CHECK(d.packet().i32(1) == 2079);
  // The same answer with one bit flipped fails its CRC.
  CHECK(feedAll(d, {0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x08, 0x00, 0x55, 0x00, 0x1F, 0x09, 0x00, 0x00,
                    0xBA, 0xBE}) == dxl::DecodeResult::CrcError);
}

TEST_CASE("Dynamixel byte stuffing: FF FF FD in the body gains an FD, the decoder drops it",
          "[hardware][dynamixel]") {
  dxl::PacketBuffer buf;
  dxl::PacketBuilder b(buf);
  b.begin(3, dxl::Instruction::Write);
  for (const std::uint8_t x : {0x74, 0x00, 0xFF, 0xFF, 0xFD, 0x01}) b.addByte(x);
  REQUIRE(b.finish());
  const auto out = bytes(buf);
  REQUIRE(out.size() == 4 + 1 + 2 + 1 + 7 + 2);
  CHECK(std::vector<std::uint8_t>(out.begin() + 8, out.end() - 2) ==
        std::vector<std::uint8_t>{0x74, 0x00, 0xFF, 0xFF, 0xFD, 0xFD, 0x01});
  CHECK(out[5] == 10);  // LEN counts the stuffed byte: INST + 7 + CRC
  CHECK(dxl::crc16({out.data(), out.size() - 2}) == (out[out.size() - 2] | (out.back() << 8)));

  // Seeded round trips of random bodies rich in FF and FD; garbage between
  // packets; a one-byte corruption is never a silently different packet.
  aegsbfn::RandomStream rng(aegsbfn::test::testSeed(2));
  dxl::PacketDecoder d;
  int stuffed = 0;
  for (int k = 0; k < 2000; ++k) {
    std::vector<std::uint8_t> body(1 + rng.below(40));
    for (auto& x : body) {
      const auto r = rng.below(4);
      x = r == 0 ? 0xFF : r == 1 ? 0xFD : static_cast<std::uint8_t>(rng.below(256));
    }
    b.begin(static_cast<std::uint8_t>(rng.below(253)), dxl::Instruction::Status);
    for (const auto x : body) b.addByte(x);
    REQUIRE(b.finish());
    auto wire = bytes(buf);
    if (wire.size() > body.size() + 10) ++stuffed;
    for (std::uint64_t g = rng.below(5); g > 0; --g)
      d.feed(static_cast<std::uint8_t>(rng.below(256)));
    d.reset();
    REQUIRE(feedAll(d, wire) == dxl::DecodeResult::Packet);
    REQUIRE(std::vector<std::uint8_t>(
                d.packet().params.begin(),
                d.packet().params.begin() + static_cast<std::ptrdiff_t>(d.packet().paramCount)) ==
            body);
    const std::size_t at = 7 + rng.below(wire.size() - 7);
    wire[at] ^= static_cast<std::uint8_t>(1 + rng.below(255));
    d.reset();
    const auto r = feedAll(d, wire);
    if (r == dxl::DecodeResult::Packet)
      REQUIRE(std::vector<std::uint8_t>(
                  d.packet().params.begin(),
                  d.packet().params.begin() + static_cast<std::ptrdiff_t>(d.packet().paramCount)) !=
              body);
    d.reset();
  }
  CHECK(stuffed > 100);
}

TEST_CASE("DynamixelBus: unit conversions with direction and offset", "[hardware][dynamixel]") {
  dxl::PtyDynamixelDevice device({1, 2});
  DynamixelBus bus(SerialPort(device.path(), 1000000), twoJoints());
  const double tick = 2 * std::numbers::pi / 4096;
  CHECK(bus.toTick(0, 0.0) == 2048);
  CHECK(bus.toTick(0, 100 * tick) == 2148);
  CHECK(bus.toTick(1, 0.5 + 100 * tick) == 1948);  // direction -1, offset 0.5 rad
  CHECK(bus.fromTick(1, 1948) == Approx(0.5 + 100 * tick).epsilon(1e-12));
  CHECK(bus.toTick(0, 100.0) == 4095);  // clamped to the servo's range
  CHECK(bus.toTick(0, -100.0) == 0);
  for (std::int32_t t = 0; t < 4096; t += 7) CHECK(bus.toTick(1, bus.fromTick(1, t)) == t);
}

TEST_CASE("DynamixelBus drives the simulated chain over a pseudo-terminal",
          "[hardware][dynamixel]") {
  dxl::PtyDynamixelDevice device({1, 2});
  DynamixelBus bus(SerialPort(device.path(), 1000000), twoJoints());
  REQUIRE(bus.configure());
  REQUIRE(bus.activate());
  aegsbfn::JointState s;
  REQUIRE(bus.read(s));
  CHECK(s.positions[0] == 0.0);
  CHECK(s.positions[1] == 0.5);
  aegsbfn::JointCommand c;
  c.positions = Eigen::Vector2d(0.3, 0.2);
  REQUIRE(bus.write(c));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // > 5 time constants
  REQUIRE(bus.read(s));
  CHECK(s.positions[0] == Approx(0.3).margin(0.01));
  CHECK(s.positions[1] == Approx(0.2).margin(0.01));
  CHECK(std::abs(s.velocities[0]) < 1.0);
  CHECK(s.sequence == 2);
  CHECK(bus.counters().timeouts == 0);
  CHECK(bus.counters().crcErrors == 0);
  CHECK(bus.toTick(1, 0.2) == device.chain().goalTicks(1));

  SECTION("a corrupted CRC is retried, a bus that corrupts everything fails") {
    device.faults().corruptEvery = 5;  // a failed attempt is always followed by a good one
    for (int k = 0; k < 10; ++k) REQUIRE(bus.read(s));
    CHECK(bus.counters().crcErrors >= 3);
    CHECK(bus.counters().retries >= bus.counters().crcErrors);  // a timeout under load adds one
    device.faults().corruptEvery = 1;
    const auto bad = bus.read(s);
    CHECK(bad.code == HardwareStatusCode::CommunicationError);
    CHECK(bad.detail ==
          "DynamixelBus: corrupted answer (CRC) from id 1 (joint 'hip') after 3 attempts");
  }
  SECTION("a servo that does not answer is a timeout naming its joint") {
    device.faults().silentId = 2;
    const auto bad = bus.read(s);
    CHECK(bad.code == HardwareStatusCode::Timeout);
    CHECK(bad.joint == 1);
    CHECK(bad.detail ==
          "DynamixelBus: no answer from id 2 (joint 'knee') within 50000 us, 3 attempts");
    device.faults().silentId = -1;
    CHECK(bus.read(s));
  }
  SECTION("a slow answer within the timeout is fine, beyond it is a timeout") {
    device.faults().delayMicros = 2000;
    CHECK(bus.read(s));
    device.faults().delayMicros = 80000;
    CHECK(bus.read(s).code == HardwareStatusCode::Timeout);
  }
  SECTION("a hardware-error status is a device fault with the bits named") {
    device.faults().alertId = 2;
    device.faults().alertBits = dxl::hardware_error::overload | dxl::hardware_error::overheating;
    const auto bad = bus.read(s);
    CHECK(bad.code == HardwareStatusCode::DeviceFault);
    CHECK(bad.joint == 1);
    CHECK(bad.detail ==
          "DynamixelBus: id 2 (joint 'knee') hardware error: overheating, overload (status 0x24)");
    CHECK(bus.counters().hardwareErrors == 1);
  }
  SECTION("a device that disappears is a device fault, not a hang or a crash") {
    device.stop();
    const auto bad = bus.read(s);
    CHECK(bad.code == HardwareStatusCode::DeviceFault);
    CHECK(bad.detail == "DynamixelBus: the device is gone (read/write failed)");
  }
}

TEST_CASE("DynamixelBus: configure reports a missing servo, bad maps are rejected",
          "[hardware][dynamixel]") {
  dxl::PtyDynamixelDevice device({1});
  DynamixelBus bus(SerialPort(device.path(), 1000000), twoJoints());
  const auto s = bus.configure();
  CHECK(s.code == HardwareStatusCode::Timeout);
  CHECK(s.detail.find("no answer from id 2 (joint 'knee')") != std::string::npos);
  aegsbfn::DynamixelBusParams p = twoJoints();
  p.joints[1].id = 1;
  p.joints[0].direction = 2;
  CHECK_THROWS_WITH(DynamixelBus(SerialPort(device.path(), 1000000), p),
                    "DynamixelBus: joint 'hip': direction must be +1 or -1, got 2; id 1 is used by "
                    "'hip' and 'knee'");
  CHECK_THROWS_WITH(SerialPort("/nonexistent/tty", 1000000),
                    "SerialPort: cannot open '/nonexistent/tty': No such file or directory");
  CHECK_THROWS_WITH(SerialPort(device.path(), 12345),
                    Catch::Contains("expected a baud rate of 9600"));
}

TEST_CASE("A guarded policy that sends NaN and wild targets puts no unsafe goal on the servos",
          "[hardware][dynamixel][guard]") {
  using namespace std::chrono_literals;
  dxl::SimulatedServoOptions servo;
  aegsbfn::DynamixelBusParams map = twoJoints();
  // The guard's limits, in ticks, are the device's safe window.
  const Eigen::Vector2d lower(-0.6, 0.0), upper(0.6, 1.0);
  aegsbfn::SafetyGuardParams limits;
  limits.lower = lower;
  limits.upper = upper;
  limits.startWindow = 0.05;
  {
    dxl::PtyDynamixelDevice idle({});
    DynamixelBus probe(SerialPort(idle.path(), 1000000), map);  // for its conversions
    servo.safeMinTick = std::min({probe.toTick(0, lower[0]), probe.toTick(1, lower[1]),
                                  probe.toTick(0, upper[0]), probe.toTick(1, upper[1])});
    servo.safeMaxTick = std::max({probe.toTick(0, lower[0]), probe.toTick(1, lower[1]),
                                  probe.toTick(0, upper[0]), probe.toTick(1, upper[1])});
  }
  dxl::PtyDynamixelDevice device({1, 2}, servo);
  device.faults().corruptEvery = 7;
  using Bus = DynamixelBus<SerialPort>;
  aegsbfn::SafetyGuard<Bus> guard(Bus(SerialPort(device.path(), 1000000), map), limits);
  REQUIRE(guard.configure());
  REQUIRE(guard.activate());
  aegsbfn::SteadyLoopClock clock;
  aegsbfn::ControlLoop loop(guard, clock, {.period = 10ms, .maxOverrunLevel = 1000});
  loop.start();
  aegsbfn::RandomStream rng(aegsbfn::test::testSeed(16));
  std::uint64_t k = 0;
  auto policy = [&](const aegsbfn::JointState&, aegsbfn::JointCommand& c) {
    ++k;
    const double r = rng.uniform();
    c.positions << 0.5 * std::sin(0.05 * double(k)), 0.5 + 0.6 * std::sin(0.03 * double(k));
    if (r < 0.05) c.positions[1] = std::numeric_limits<double>::quiet_NaN();
    if (r > 0.9) c.positions[0] = rng.uniform() < 0.5 ? 1e300 : -1e300;
    return true;
  };
  for (int j = 0; j < 150; ++j) {
    if (guard.mode() == aegsbfn::GuardMode::SafeHold && j % 20 == 0) loop.requestReset();
    loop.runPeriod(policy);
  }
  device.stop();
  CHECK(device.chain().goalWrites() > 100);
  CHECK(device.chain().unsafeGoals() == 0);
  CHECK(guard.counters().nonFiniteCommands > 0);
  CHECK(guard.counters().positionClamps > 0);
  CHECK(guard.hardware().counters().crcErrors > 0);
}

namespace {

// A model whose joints jump to their goals at each step and whose trunk
// reports the steps taken, so that the bytes read back can be predicted.
class StepCountingModel final : public dxl::ServoChainModel {
 public:
  explicit StepCountingModel(std::size_t n) : ticks_(n, 2048.0), goals_(n, 2048) {}
  void setGoal(std::size_t servo, std::int32_t tick) override { goals_[servo] = tick; }
  void advance(double dt) override {
    time_ += dt;
    ++steps_;
    for (std::size_t i = 0; i < ticks_.size(); ++i) ticks_[i] = goals_[i];
  }
  [[nodiscard]] double positionTicks(std::size_t servo) const override { return ticks_[servo]; }
  [[nodiscard]] double velocityTicksPerSecond(std::size_t) const override { return 0.0; }
  [[nodiscard]] bool unsafeGoal(std::size_t, std::int32_t tick) const override {
    return tick > 3000;
  }
  [[nodiscard]] dxl::TrunkImuFields trunk() const override {
    return {
        .pitchRate = -0.25 * double(steps_), .pitch = 0.125 * double(steps_), .chestHeight = 0.3};
  }
  [[nodiscard]] double time() const override { return time_; }

 private:
  std::vector<double> ticks_;
  std::vector<std::int32_t> goals_;
  double time_ = 0.0;
  int steps_ = 0;
};

}  // namespace

TEST_CASE(
    "Simulated chain in lockstep: one period per Sync Write of goals, a trunk IMU "
    "sub-controller read with Read, goals the model calls unsafe counted",
    "[hardware][dynamixel]") {
  StepCountingModel model(2);
  dxl::SimulatedServoOptions options;
  options.lockstepPeriod = 0.01;
  options.imuId = dxl::trunk_imu::defaultId;
  dxl::PtyDynamixelDevice device({1, 2}, options, &model);
  aegsbfn::DynamixelBusParams p = twoJoints();
  p.joints[1].offset = 0.0;
  DynamixelBus<> bus(SerialPort(device.path(), 1000000), p);
  REQUIRE(bus.configure());
  REQUIRE(bus.activate());

  // No Sync Write yet: the device does not move, however long it waits.
  aegsbfn::TrunkImuReading imu;
  REQUIRE(aegsbfn::readTrunkImu(bus, dxl::trunk_imu::defaultId, imu));
  CHECK(imu.pitch == 0.0);
  CHECK(imu.chestHeight == Approx(0.3).epsilon(1e-7));  // float32
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  std::array<std::uint8_t, 4> millis{};
  REQUIRE(bus.readRegisters(dxl::trunk_imu::defaultId, dxl::trunk_imu::millis, millis));
  CHECK(millis == std::array<std::uint8_t, 4>{0, 0, 0, 0});
  std::array<std::uint8_t, 3> header{};
  REQUIRE(bus.readRegisters(dxl::trunk_imu::defaultId, dxl::trunk_imu::modelNumber, header));
  CHECK(header[0] == (dxl::trunk_imu::modelNumberValue & 0xFF));
  CHECK(header[1] == (dxl::trunk_imu::modelNumberValue >> 8));

  aegsbfn::JointCommand c;
  c.positions = Eigen::Vector2d(0.5, -0.25);
  for (int k = 1; k <= 3; ++k) {
    REQUIRE(bus.write(c));
    aegsbfn::JointState s;
    REQUIRE(bus.read(s));  // the Sync Read follows the Sync Write: one period on
    CHECK(s.positions[0] == bus.fromTick(0, bus.toTick(0, 0.5)));
    REQUIRE(aegsbfn::readTrunkImu(bus, dxl::trunk_imu::defaultId, imu));
    CHECK(imu.pitch == 0.125 * k);
    CHECK(imu.pitchRate == -0.25 * k);
  }
  REQUIRE(bus.readRegisters(dxl::trunk_imu::defaultId, dxl::trunk_imu::millis, millis));
  CHECK(millis[0] == 30);  // three periods of 10 ms

  // A goal the model calls unsafe (tick > 3000: q > 1.46 rad) is counted.
  c.positions = Eigen::Vector2d(1.6, 0.0);
  REQUIRE(bus.write(c));
  aegsbfn::JointState s;
  REQUIRE(bus.read(s));
  // An ID that is no device times out, naming it.
  const aegsbfn::HardwareStatus missing = aegsbfn::readTrunkImu(bus, 201, imu);
  CHECK(missing.code == HardwareStatusCode::Timeout);
  CHECK(missing.detail.find("id 201") != std::string::npos);
  device.stop();
  CHECK(device.chain().lockstepSteps() == 4);
  CHECK(device.chain().goalWrites() == 8);
  CHECK(device.chain().unsafeGoals() == 1);
  CHECK(device.chain().imuReads() == 7);
  CHECK_THROWS_WITH(dxl::SimulatedDynamixelChain({1, 200}, options),
                    "SimulatedDynamixelChain: the IMU's id 200 is also a servo's");
}
