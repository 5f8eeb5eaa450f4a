// scripted_joints.hpp - ScriptedJoints, a JointHardware whose readings the
// test sets directly and whose writes are logged, for the SafetyGuard and
// ControlLoop tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"

namespace aegsbfn::test {

struct ScriptedJoints {
  std::vector<std::string> names{"hip", "knee", "ankle"};
  JointState reading;        ///< what read() returns
  bool failRead = false;     ///< read() fails with Timeout
  bool freezeClock = false;  ///< read() does not advance the timestamp
  bool mirror = true;        ///< a write becomes the next reading's positions
  HardwareStatusCode writeResult = HardwareStatusCode::Ok;
  std::vector<Eigen::VectorXd> writes;  ///< every command that reached the joints
  JointLifecycle lifecycle{"ScriptedJoints"};

  ScriptedJoints() { reading.resize(3); }

  [[nodiscard]] const std::vector<std::string>& jointNames() const { return names; }
  HardwareStatus configure() { return lifecycle.configure(); }
  HardwareStatus activate() { return lifecycle.activate(); }
  HardwareStatus deactivate() { return lifecycle.deactivate(); }
  HardwareStatus read(JointState& out) {
    if (failRead) return {HardwareStatusCode::Timeout, -1, {}};
    if (!freezeClock) {
      reading.timestamp += 0.01;
      ++reading.sequence;
    }
    out = reading;
    return {};
  }
  HardwareStatus write(const JointCommand& c) {
    if (writeResult != HardwareStatusCode::Ok) return {writeResult, -1, {}};
    writes.push_back(c.positions);
    if (mirror) reading.positions = c.positions;
    return {};
  }
};
static_assert(JointHardware<ScriptedJoints>, "ScriptedJoints must satisfy JointHardware");

}  // namespace aegsbfn::test
