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
#include "standup/standup_task.hpp"

namespace aegsbfn::examples {

/// The configuration of a stand-up run as aegsbfn-standup declares it (the
/// same keys and defaults; a key the run does not use is read and ignored),
/// usable as the Setup of makeAgent().
struct StandUpRunConfig {
  static constexpr int StateDim = 8;
  static constexpr int ActionDim = 3;
  using Noise = ValueScaledLowPassNoise;

  StandUpParams task = standUpExperimentParams();
  Noise::Params noise{
      .sigma = 0.3, .tau = 0.1, .dt = 0.01, .v0 = -6.0, .v1 = -1.0, .minScale = 0.1};
  SuccessSettling::Params settle{.window = 100, .floor = 1.0};
  std::int64_t settleGreedyEvery = 0;
  StandUpPerturbation perturbation;
  std::int64_t trajectoryEvery = 500;
  AgentConfig agent = [] {
    AgentConfig c;
    c.uMax = {std::numbers::pi / 36.0};
    c.actorShape = {1.0, 0.57, 1.0, 0.57, 1.0, 0.57, 1.0, 0.57};
    c.criticShape = c.actorShape;
    c.gridLower = {-2.0, -3.0, 0.0, -3.0, -1.0, -3.0, -0.8, -3.0};
    c.gridUpper = {0.0, 3.0, 2.0, 3.0, 0.2, 3.0, 1.4, 3.0};
    c.gridCounts = {3, 3, 3, 3, 3, 3, 3, 3};
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 3000;
    r.evalEpisodes = 1;
    return r;
  }();

  void declare(ParameterTable& t) {
    run.declare(t);
    agent.declare(t);
    t.add("task.dt", &task.dt, "control period, s");
    t.add("task.trial_seconds", &task.trialSeconds, "trial length, s");
    t.add("task.u_max", &task.uMax, "largest servo-target change per step, rad");
    t.add("task.start_angles", &task.startAngles, "seated start: hip, knee, ankle pitch, rad");
    t.add("task.start_hip_x", &task.startHipX, "start x of the hip centre, m");
    t.add("task.start_trunk_pitch", &task.startTrunkPitch, "start trunk pitch, rad");
    t.add("task.start_target_offset", &task.startTargetOffset,
          "start servo targets minus start_angles, rad");
    t.add("task.seat_height", &task.seatHeight, "seat-top height, m");
    t.add("task.l_stand", &task.lStand, "chest height standing, m");
    t.add("task.l_down", &task.lDown, "chest height fallen, m");
    t.add("task.height_weight", &task.heightWeight, "reward weight");
    t.add("task.fall_reward", &task.fallReward, "reward of the fall step");
    t.add("task.step_bonus", &task.stepBonus, "reward constant per step");
    t.add("task.max_forward_pitch", &task.maxForwardPitch, "fall pitch forward, rad");
    t.add("task.max_backward_pitch", &task.maxBackwardPitch, "fall pitch backward, rad");
    t.add("task.success_tolerance", &task.successTolerance, "success tolerance, m");
    t.add("task.balance_seconds", &task.balanceSeconds, "success balance time, s");
    t.add("task.servo_kp", &task.servoKp, "servo stiffness, N m/rad");
    t.add("task.servo_kd", &task.servoKd, "servo damping, N m s/rad");
    t.addOptionalList("task.target_lower", &task.targetLower, "lowest servo targets, rad");
    t.addOptionalList("task.target_upper", &task.targetUpper, "highest servo targets, rad");
    t.add("task.perturb_joint_angle", &perturbation.jointAngle, "(unused here)");
    t.add("task.perturb_seat_height", &perturbation.seatHeight, "(unused here)");
    t.add("task.perturb_trunk_pitch", &perturbation.trunkPitch, "(unused here)");
    t.add("task.perturb_push", &perturbation.pushForce, "(unused here)");
    t.add("task.perturb_push_start", &perturbation.pushStart, "(unused here)");
    t.add("task.perturb_push_seconds", &perturbation.pushSeconds, "(unused here)");
    t.add("task.trajectory_every", &trajectoryEvery, "(unused here)");
    t.add("noise.sigma", &noise.sigma, "low-pass noise sd (checked against the checkpoint)");
    t.add("noise.tau", &noise.tau, "low-pass noise time constant, s");
    t.add("noise.v0", &noise.v0, "value scaling v0");
    t.add("noise.v1", &noise.v1, "value scaling v1");
    t.add("noise.min_scale", &noise.minScale, "value scaling floor");
    t.add("noise.settle_floor", &settle.floor, "(unused here)");
    t.add("noise.settle_window", &settle.window, "(unused here)");
    t.add("noise.settle_greedy_every", &settleGreedyEvery, "(unused here)");
  }

  [[nodiscard]] Noise makeNoise(double dt) const {
    Noise::Params p = noise;
    p.dt = dt;
    return Noise(p);
  }

  /// Throws UsageError when the task and agent disagree (as aegsbfn-standup does).
  void validate() const {
    task.validate();
    if (task.dt != agent.dt)
      throw UsageError("task.dt = " + std::to_string(task.dt) +
                       " differs from agent.dt = " + std::to_string(agent.dt));
    if (agent.uMax.size() != 1 || agent.uMax[0] != task.uMax)
      throw UsageError("agent.u_max must be one value equal to task.u_max = " +
                       std::to_string(task.uMax));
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
