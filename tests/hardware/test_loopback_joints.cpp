// LoopbackJoints and the JointHardware protocol: lifecycle, mirroring,
// rejection of bad commands with reasons, and the concept itself.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"

using aegsbfn::HardwareStatusCode;
using aegsbfn::JointCommand;
using aegsbfn::JointState;
using aegsbfn::LoopbackJoints;

namespace {

struct NotHardware {
  int jointNames() const { return 0; }
};
static_assert(!aegsbfn::JointHardware<NotHardware>,
              "a type without the protocol must not satisfy it");

LoopbackJoints threeJoints() {
  Eigen::VectorXd lo(3), hi(3);
  lo << -1.0, 0.0, -0.5;
  hi << 1.0, 2.0, 0.5;
  LoopbackJoints j({"hip", "knee", "ankle"}, 0.01, lo, hi);
  REQUIRE(j.configure());
  REQUIRE(j.activate());
  return j;
}

JointCommand positions(double a, double b, double c) {
  JointCommand cmd;
  cmd.positions.resize(3);
  cmd.positions << a, b, c;
  return cmd;
}

}  // namespace

TEST_CASE("LoopbackJoints mirrors commands and advances its clock", "[hardware]") {
  LoopbackJoints j = threeJoints();
  REQUIRE(j.write(positions(0.2, 1.0, -0.1)));
  j.advance();
  JointState s;
  REQUIRE(j.read(s));
  CHECK(s.positions == Eigen::Vector3d(0.2, 1.0, -0.1));
  CHECK(
      s.velocities.isApprox(Eigen::Vector3d(20.0, 100.0, -10.0)));  // finite difference over 10 ms
  CHECK(s.efforts.isZero());
  CHECK(s.timestamp == Approx(0.01));
  CHECK(s.sequence == 1);

  JointCommand cmd = positions(0.3, 1.0, -0.1);
  cmd.velocities = Eigen::Vector3d(0.5, 0.0, 0.0);
  cmd.feedforward = Eigen::Vector3d(0.1, 0.2, 0.3);
  REQUIRE(j.write(cmd));
  j.setStep(0.02);
  j.advance();
  REQUIRE(j.read(s));
  CHECK(s.velocities == Eigen::Vector3d(0.5, 0.0, 0.0));
  CHECK(s.efforts == Eigen::Vector3d(0.1, 0.2, 0.3));
  CHECK(s.timestamp == Approx(0.03));
  CHECK(s.sequence == 2);
}

TEST_CASE("LoopbackJoints lifecycle refuses calls out of order", "[hardware]") {
  LoopbackJoints j({"a"});
  JointState s;
  CHECK(j.read(s).code == HardwareStatusCode::NotConfigured);
  CHECK(j.activate().code == HardwareStatusCode::NotConfigured);
  REQUIRE(j.configure());
  JointCommand c;
  c.positions = Eigen::VectorXd::Constant(1, 0.1);
  CHECK(j.write(c).code == HardwareStatusCode::NotActive);
  REQUIRE(j.activate());
  CHECK(j.write(c));
  REQUIRE(j.deactivate());
  CHECK(j.write(c).code == HardwareStatusCode::NotActive);
}

TEST_CASE("LoopbackJoints rejects bad commands with a reason and keeps its state", "[hardware]") {
  LoopbackJoints j = threeJoints();
  REQUIRE(j.write(positions(0.1, 0.2, 0.3)));
  j.advance();
  JointState before;
  REQUIRE(j.read(before));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto s = j.write(positions(0.0, nan, 0.0));
  CHECK(s.code == HardwareStatusCode::NonFiniteCommand);
  CHECK(s.joint == 1);
  CHECK(s.detail == "target position[1] is nan");
  CHECK(toString(s.code) == "non_finite_command");

  s = j.write(positions(0.0, 2.5, 0.0));
  CHECK(s.code == HardwareStatusCode::OutOfRange);
  CHECK(s.joint == 1);
  CHECK(s.detail.find("outside [0, 2]") != std::string::npos);

  JointCommand shortCmd;
  shortCmd.positions = Eigen::Vector2d(0.0, 0.0);
  s = j.write(shortCmd);
  CHECK(s.code == HardwareStatusCode::SizeMismatch);
  CHECK(s.detail == "expected 3 target positions, got 2");

  JointCommand inf = positions(0.0, 0.0, 0.0);
  inf.feedforward = Eigen::Vector3d(0.0, 0.0, std::numeric_limits<double>::infinity());
  CHECK(j.write(inf).code == HardwareStatusCode::NonFiniteCommand);

  j.advance();  // the rejected commands must not have replaced the stored one
  JointState after;
  REQUIRE(j.read(after));
  CHECK(after.positions == before.positions);
}

TEST_CASE("LoopbackJoints validates its construction in one message", "[hardware]") {
  CHECK_THROWS_WITH(
      LoopbackJoints({"a", "a"}, -1.0),
      "LoopbackJoints: joint name 'a' appears twice; step must be finite and > 0, got -1");
  CHECK_THROWS_WITH(LoopbackJoints({}), "LoopbackJoints: expected at least one joint name");
  CHECK_THROWS_WITH(LoopbackJoints({"a"}, 0.01, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)),
                    "LoopbackJoints: expected 0 or 1 lower/upper limits, got 2/2");
}
