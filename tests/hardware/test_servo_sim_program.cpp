// aegsbfn-servo-sim, the program: started as a child process, it prints its
// pseudo-terminal's path, DynamixelBus drives it, and after --exit-after the
// device disappears and the bus says so; the program's summary counts what
// it received.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>

#include <sys/wait.h>

#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/serial_port.hpp"

#ifndef AEGSBFN_SERVO_SIM
#error "AEGSBFN_SERVO_SIM must name the aegsbfn-servo-sim executable"
#endif

TEST_CASE("aegsbfn-servo-sim answers DynamixelBus and then disappears",
          "[hardware][dynamixel][program]") {
  FILE* child = ::popen(AEGSBFN_SERVO_SIM " --servos 3 --exit-after 1.5 2>&1", "r");
  REQUIRE(child != nullptr);
  char line[512] = {};
  REQUIRE(std::fgets(line, sizeof line, child) != nullptr);
  std::string path(line);
  while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
  REQUIRE(path.rfind("/dev/pts/", 0) == 0);

  aegsbfn::DynamixelBusParams p;
  p.joints = {{"a", 1, 1, 0.0}, {"b", 2, 1, 0.0}, {"c", 3, -1, 0.1}};
  p.timeout = std::chrono::milliseconds(50);
  aegsbfn::DynamixelBus bus(aegsbfn::SerialPort(path, 1000000), p);
  REQUIRE(bus.configure());
  REQUIRE(bus.activate());
  aegsbfn::JointCommand c;
  c.positions = Eigen::Vector3d(0.2, -0.2, 0.3);
  aegsbfn::JointState s;
  for (int k = 0; k < 20; ++k) {
    REQUIRE(bus.write(c));
    REQUIRE(bus.read(s));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(s.positions[2] == Approx(0.3).margin(0.01));
  aegsbfn::HardwareStatus gone;
  for (int k = 0; k < 400 && gone.ok(); ++k) {
    gone = bus.read(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(gone.code == aegsbfn::HardwareStatusCode::DeviceFault);
  std::string rest;
  while (std::fgets(line, sizeof line, child)) rest += line;
  const int status = ::pclose(child);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  INFO(rest);  // 20 Sync Writes x 3 servos
  CHECK(rest.find(" 60 goal writes, 0 unsafe goals") != std::string::npos);
}

TEST_CASE("aegsbfn-servo-sim reads its numbers with the config's parser: a bad one is exit 2",
          "[hardware][dynamixel][program]") {
  for (const auto& [args, message] :
       {std::pair<std::string, std::string>{"--servos -1",
                                            "--servos: expected a whole number "
                                            "from 1 to 252, got '-1'"},
        {"--servos 99999999999999999999",
         "--servos: expected a whole number from 1 to 252, got '99999999999999999999'"},
        {"--delay-us 1e1", "--delay-us: expected a whole number from 0 to 10000000, got '1e1'"},
        {"--period nan", "--period: expected a finite number"},
        {"--safe-ticks 0 4096",
         "--safe-ticks: expected a whole number from 0 to 4095, got "
         "'4096'"}}) {
    INFO(args);
    FILE* child = ::popen((std::string(AEGSBFN_SERVO_SIM) + " " + args + " 2>&1").c_str(), "r");
    REQUIRE(child != nullptr);
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, child) != nullptr) out += buf;
    const int status = ::pclose(child);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK_THAT(out, Catch::Contains(message));
  }
}
