// examples/hardware/run_program.hpp - the parts of aegsbfn-run (run.cpp) that
// do not depend on the command line: the stand-up run's configuration (the
// config.yaml keys of aegsbfn-standup, so a run folder's config.yaml builds
// the same agent type), the target specification ("sim", "loopback",
// "dynamixel:/dev/PATH?baud=N"), the guard parameters matched to the task,
// and StandUpGuardedPolicy, the greedy stand-up controller as a ControlLoop
// policy (docs/hardware.md, "Running a learned controller").
//
// The policy is the training task's control law with the agent's greedy
// action (Kanoh & Itoh 2007, eq. 1 without noise): per period
//   s = (q_hip, dq_hip, q_knee, dq_knee, q_ankle, dq_ankle, pitch, dpitch),
//   u = clip(greedy(s), -u_max, u_max),
//   target = clamp(target + u, target_lower, target_upper),
// from the task's start targets (start_angles + start_target_offset), exactly
// as StandUpTask::step does, so that on the in-process plant a transparent
// guard reproduces the task's greedy trial bit for bit. The joint angles and
// rates come from the JointState the guard read; the trunk pitch and rate
// from an ImuSource (the plant's chest IMU in-process; a constant upright,
// still trunk with --imu none, which is not the trained state).
//
// Thread safety: one thread per object.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "aegsbfn/learning/success_settling.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "common/learning_program.hpp"
#include "common/number_parse.hpp"
#include "common/parameter_table.hpp"
#include "standup/standup_setup.hpp"
#include "standup/standup_task.hpp"

namespace aegsbfn::examples {

/// The configuration of a stand-up run: aegsbfn-standup's keys and defaults
/// (StandUpSetup) with the run.* and agent.* keys, so that a run folder's
/// config.yaml builds the same agent type; usable as the Setup of makeAgent().
struct StandUpRunConfig : StandUpSetup {
  void declare(ParameterTable& t) {
    run.declare(t);
    agent.declare(t);
    StandUpSetup::declare(t);
  }

  /// Resolves the loaded config into a runnable one: binds the task to the
  /// agent (bindTaskToAgent: the task's dt and u_max are the agent's) and
  /// validates it; throws UsageError when a parameter is bad (as
  /// aegsbfn-standup refuses it).
  void resolve() {
    try {
      bindTaskToAgent();
      StandUpSetup::validate();
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
};

/// Where the controller's commands go.
struct RunTarget {
  enum class Kind { Sim, Loopback, Dynamixel };
  Kind kind = Kind::Sim;
  std::string device;  ///< Dynamixel: the serial device path
  int baud = 1000000;  ///< Dynamixel: bits per second
};

/// Parses "sim", "loopback" or "dynamixel:/dev/PATH[?baud=N]".
/// @throws UsageError naming what was expected and what came
[[nodiscard]] inline RunTarget parseRunTarget(const std::string& text) {
  RunTarget t;
  if (text == "sim") return t;
  if (text == "loopback") {
    t.kind = RunTarget::Kind::Loopback;
    return t;
  }
  const std::string prefix = "dynamixel:";
  if (text.rfind(prefix, 0) != 0)
    throw UsageError("--target: expected sim, loopback or dynamixel:/dev/PATH[?baud=N], got '" +
                     text + "'");
  t.kind = RunTarget::Kind::Dynamixel;
  std::string rest = text.substr(prefix.size());
  if (const auto q = rest.find('?'); q != std::string::npos) {
    const std::string query = rest.substr(q + 1);
    rest = rest.substr(0, q);
    if (query.rfind("baud=", 0) != 0)
      throw UsageError("--target: expected '?baud=N' after the device path, got '?" + query + "'");
    std::string why;
    const auto baud = parseWholeNumber<std::int64_t>(query.substr(5), 1, 100000000, why);
    if (!baud) throw UsageError("--target: baud: " + why);
    t.baud = static_cast<int>(*baud);
  }
  if (rest.empty() || rest[0] != '/')
    throw UsageError("--target: expected an absolute device path after 'dynamixel:', got '" + rest +
                     "'");
  t.device = rest;
  return t;
}

/// The guard's limits matched to the stand-up task (--limits task): every
/// command the task can give passes unchanged while the joints start where
/// the task starts. After the first command the targets move by at most
/// u_max per period; the first may jump from the measured position to the
/// start targets (start_angles + start_target_offset, pressed past the
/// settled posture) plus one step. With `jump` = max |start_target_offset| +
/// u_max, the bound of that first jump, the velocity limit is (jump + u_max)
/// / T and the acceleration limit twice that over T (a full reversal). When
/// the measured start lies within `jump` of the start targets, the start
/// window is 0 and the ramp as fast as the velocity limit (the first command
/// goes through); otherwise the library's start window and 0.5 rad/s ramp
/// bring the joints to the policy's targets.
/// @param uMax rad; @param dt T, s; @param startOffset rad (3)
/// @param startDistance max |start targets - measured position|, rad
inline void matchGuardToTask(SafetyGuardParams& g, double uMax, double dt,
                             const std::vector<double>& startOffset, double startDistance) {
  double jump = uMax;
  for (double o : startOffset) jump = std::max(jump, std::abs(o) + uMax);
  const double v = (jump + uMax) / dt;
  g.maxVelocity = v;
  g.maxAcceleration = 2.0 * v / dt;
  g.period = dt;
  if (startDistance <= jump) {
    g.rampVelocity = v;
    g.startWindow = 0.0;
  }
}

/// Trunk pitch and pitch rate (rad, rad/s; forward lean > 0) for the state.
using ImuSource = std::function<std::pair<double, double>()>;

/// The greedy stand-up controller as a ControlLoop policy (see the file comment).
template <class Agent>
class StandUpGuardedPolicy {
 public:
  /// @param agent the loaded agent (not owned)
  /// @param task  the task parameters (u_max, start targets)
  /// @param targetLower,targetUpper the task's target range, rad (hip, knee, ankle)
  /// @param imu   the trunk's pitch and rate
  StandUpGuardedPolicy(Agent& agent, const StandUpParams& task, Eigen::Vector3d targetLower,
                       Eigen::Vector3d targetUpper, ImuSource imu)
      : agent_(agent),
        uMax_(task.uMax),
        lower_(std::move(targetLower)),
        upper_(std::move(targetUpper)),
        imu_(std::move(imu)) {
    for (Index j = 0; j < 3; ++j)
      start_[j] = task.startAngles[std::size_t(j)] + task.startTargetOffset[std::size_t(j)];
    targets_ = start_;
  }

  bool operator()(const JointState& js, JointCommand& command) {
    const auto [pitch, pitchRate] = imu_();
    state_ << js.positions[0], js.velocities[0], js.positions[1], js.velocities[1], js.positions[2],
        js.velocities[2], pitch, pitchRate;
    lastPitch_ = pitch;
    const auto a = agent_.greedyAction(state_);
    for (Index j = 0; j < 3; ++j) {
      const double u = std::clamp(double(a[j]), -uMax_, uMax_);
      targets_[j] = std::clamp(targets_[j] + u, lower_[j], upper_[j]);
      command.positions[j] = targets_[j];
    }
    return true;
  }

  [[nodiscard]] const Eigen::Vector3d& targets() const noexcept { return targets_; }
  [[nodiscard]] const Eigen::Vector3d& startTargets() const noexcept { return start_; }
  [[nodiscard]] double lastPitch() const noexcept { return lastPitch_; }

 private:
  Agent& agent_;
  double uMax_;
  Eigen::Vector3d lower_, upper_, start_, targets_;
  ImuSource imu_;
  Eigen::Matrix<double, 8, 1> state_;
  double lastPitch_ = 0.0;
};

}  // namespace aegsbfn::examples
