// examples/standup/standup_task.hpp - StandUpTask, the paper's first
// experiment (Kanoh & Itoh 2007, §4.1; docs/standup.md): the sagittal HOAP-1
// plant (aegsbfn::SagittalHumanoid) seated on the chair learns to stand up.
//
// State (8-D, rad and rad/s): s = (hip pitch, its rate, knee, its rate,
// ankle pitch, its rate, trunk pitch, its rate), the plant's joint encoders
// and the chest IMU's pitch (forward lean > 0). Action (3-D, rad): the change
// of the hip, knee and ankle servo targets in one control step, both legs
// together; clipped to |u_j| <= uMax (pi/36, the paper's u_max), and the
// targets clamped to the target range, by default the joint limits (both
// counted).
//
// Reward (a reading of the garbled eq. 16, see docs/standup.md):
//   r(t) = stepBonus - heightWeight * (lStand - y) / (lStand - lDown)
//                                                            while running,
//   r(t) = fallReward (-20)                                  on the fall step,
// with stepBonus = 0 by default (other values are a variant, not the
// paper's) and y the chest height: the chest_imu frame above the floor
// (0.351 m when standing straight with this model, so the paper's lStand =
// 0.35 m and lDown = 0.20 m are kept as they are).
//
// Fall (terminal): a trunk, thigh or shank sphere touches the floor, or
// y < lDown, or the trunk pitch leaves [-maxBackwardPitch, maxForwardPitch].
// Time limit: trialSeconds (10 s) -> truncated (bootstraps).
// A non-finite action (NaN, +-inf) ends the trial before it reaches the
// plant: terminal, fallReward, outcome NonFiniteAction (a step of the trial
// in steps(), the plant neither commanded nor stepped).
// Success (success() after the trial): the trial ran to its time limit
// without a fall, and at its end the feet are on the floor, nothing is on the
// seat, |y - lStand| <= successTolerance (0.02 m), and the robot has stood on
// its feet alone (feet on the floor, nothing on the seat, no fall) for the
// last balanceSeconds (2 s) without a break.
//
// Two names for how a trial ends: status() (StandUpStatus) is the task's
// own state, running or ended and how (fell, stood, timed out, simulation
// failure, non-finite action); outcome() (StandUpOutcome) is the finer
// reading of a finished trial that trials.csv records (stood / seated / up
// but not balanced / fell backward / fell forward / sim_failed /
// non_finite_action). With trialStats() (the highest chest, when the seat was
// left, the time off the seat and on the feet alone, the trunk pitch range)
// it shows progress between successes.
//
// Thread safety: one thread per object (the plant is not thread-safe).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/assert.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/learning/actor_critic_params.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/simbody/sagittal_humanoid.hpp"
#include "aegsbfn/simbody/trajectory_recorder.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"

namespace aegsbfn::examples {

/// How a stand-up trial is going, or how it ended.
enum class StandUpStatus {
  Running,          ///< not ended yet
  Fell,             ///< terminal: fell (see the file comment)
  Stood,            ///< reached the time limit and success() holds
  TimedOut,         ///< reached the time limit without success
  SimFailed,        ///< the plant failed to integrate a step (treated as a fall)
  NonFiniteAction,  ///< the action held a NaN or an infinity (not sent to the plant)
};

[[nodiscard]] constexpr const char* toString(StandUpStatus o) noexcept {
  switch (o) {
    case StandUpStatus::Running:
      return "running";
    case StandUpStatus::Fell:
      return "fell";
    case StandUpStatus::Stood:
      return "stood";
    case StandUpStatus::TimedOut:
      return "timed out";
    case StandUpStatus::SimFailed:
      return "simulation failure";
    case StandUpStatus::NonFiniteAction:
      return "non-finite action";
  }
  return "unknown";
}

/// How a finished trial ended, finer than StandUpStatus (trials.csv's outcome).
enum class StandUpOutcome {
  Running,          ///< not ended yet
  Stood,            ///< success()
  Seated,           ///< reached the time limit with something on the seat
  Up,               ///< reached the time limit off the seat, but not a success
  FellBackward,     ///< fell with the trunk pitched back (pitch < 0 at the fall)
  FellForward,      ///< fell with the trunk pitched forward (pitch >= 0 at the fall)
  SimFailed,        ///< the plant failed to integrate a step
  NonFiniteAction,  ///< the action held a NaN or an infinity (not sent to the plant)
};

[[nodiscard]] constexpr const char* toString(StandUpOutcome c) noexcept {
  switch (c) {
    case StandUpOutcome::Running:
      return "running";
    case StandUpOutcome::Stood:
      return "stood";
    case StandUpOutcome::Seated:
      return "seated";
    case StandUpOutcome::Up:
      return "up";
    case StandUpOutcome::FellBackward:
      return "fell_backward";
    case StandUpOutcome::FellForward:
      return "fell_forward";
    case StandUpOutcome::SimFailed:
      return "sim_failed";
    case StandUpOutcome::NonFiniteAction:
      return "non_finite_action";
  }
  return "unknown";
}

/// What the current (or just finished) trial did, over its observations
/// from the start state on (the step of a simulation failure adds none).
struct StandUpTrialStats {
  double maxChestHeight = 0.0;       ///< m
  std::int64_t seatLeftStep = -1;    ///< first step after which nothing touched the seat; -1: never
  std::int64_t offSeatSteps = 0;     ///< steps after which nothing touched the seat
  std::int64_t longestStanding = 0;  ///< longest run of steps on the feet alone
  double maxTrunkPitch = 0.0;        ///< rad, forward > 0
  double minTrunkPitch = 0.0;        ///< rad
  /// Mean of |u_j| / uMax over the trial's steps and the 3 joints, after
  /// the clip (0: no motion, 1: every command at the bound).
  double meanAbsAction = 0.0;
};

/// Parameters of StandUpTask (config keys task.*; docs/standup.md).
struct StandUpParams {
  std::string robotUrdf = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf";
  std::string chairUrdf = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/chair.urdf";
  /// Control period, s (the plant's control step). The programs set it
  /// from agent.dt; the default is the learner's (the paper's 0.01 s).
  double dt = ActorCriticParams{}.dt;
  double trialSeconds = 10.0;  ///< t_total, s
  /// Largest target change per step, rad. The programs set it from
  /// agent.u_max; the default is the learner's (the paper's pi/36).
  double uMax = GullapalliParams{}.uMax.front();
  /// Seated start: hip pitch, knee, ankle pitch (rad). The feet are drawn
  /// back (knee 110 deg, ankle -20 deg): with the shank vertical (knee 90
  /// deg, ankle 0) no motion within the torque limits rises from the seat.
  std::vector<double> startAngles{-std::numbers::pi / 2, 110.0 * std::numbers::pi / 180.0,
                                  -20.0 * std::numbers::pi / 180.0};
  double startHipX = -0.087;  ///< hip centre x in the chair frame, m
  /// Seat-top height, m; 0 keeps the chair file's (0.108 m).
  double seatHeight = 0.0;
  double startTrunkPitch = 0.0;  ///< rad, forward > 0
  /// Start servo targets minus start_angles (hip, knee, ankle; rad), held
  /// while the plant settles and at the trial's start; zero: the targets are
  /// the start posture. A more flexed knee target presses the robot onto
  /// the seat.
  std::vector<double> startTargetOffset{0.0, 0.0, 0.0};
  double lStand = 0.35;       ///< chest height standing, m
  double lDown = 0.20;        ///< chest height fallen, m (also a fall criterion)
  double heightWeight = 1.0;  ///< weight of the chest-height term
  double fallReward = -20.0;  ///< reward of the fall step
  /// Constant added to every step that does not fall (0: the reading as is;
  /// 1 makes every running step's reward >= 0 at y >= l_down, so ending the
  /// trial early never pays; a variant, docs/reproducing.md).
  double stepBonus = 0.0;
  double maxForwardPitch = 1.4;    ///< rad; trunk pitch beyond it is a fall
  double maxBackwardPitch = 0.8;   ///< rad; trunk pitch below minus it is a fall
  double successTolerance = 0.02;  ///< m, |y - lStand| at the end
  double balanceSeconds = 2.0;     ///< s standing on the feet alone before the end
  /// Servo gains of the lumped leg pairs (hip, knee, ankle pitch): kp in
  /// N m/rad, kd in N m s/rad. The defaults are the plant's
  /// (SagittalHumanoidOptions::defaultPlantOptions, docs/simulation.md).
  std::vector<double> servoKp{40.0, 40.0, 30.0};
  std::vector<double> servoKd{1.0, 1.0, 0.5};
  /// Range of the servo targets (hip, knee, ankle pitch), rad: after adding
  /// u the targets are clamped to it. Empty (default): the joint limits.
  /// A narrower range (standUpExperimentParams keeps the hip and ankle
  /// targets from passing the upright stance) must lie within the joint
  /// limits and hold the start angles.
  std::vector<double> targetLower;
  std::vector<double> targetUpper;
  /// A horizontal push on the trunk (world x, N; forward > 0), applied
  /// 0.10 m above the hip axis from pushStart for pushSeconds of each trial
  /// (0: none, the default; perturbed evaluation starts use it).
  double pushForce = 0.0;
  double pushStart = 5.0;    ///< s from the trial's start
  double pushSeconds = 0.2;  ///< s
  /// Drawn learning starts (ours, not the paper's, whose start is one
  /// posture): while these are not all 0, each learning trial's reset draws
  /// its start angles (each within +- startDrawJointAngle, rad), seat height
  /// (+- startDrawSeatHeight, m) and start trunk pitch (+-
  /// startDrawTrunkPitch, rad) uniformly around the values above, as
  /// perturbedStart does, and settles the plant there; greedy evaluations
  /// (setEvaluation) start from the values themselves. All 0, the default:
  /// every trial starts from the one settled posture.
  double startDrawJointAngle = 0.0;
  double startDrawSeatHeight = 0.0;
  double startDrawTrunkPitch = 0.0;

  /// True when learning trials draw their starts (see startDrawJointAngle).
  [[nodiscard]] bool drawsStarts() const noexcept {
    return startDrawJointAngle > 0.0 || startDrawSeatHeight > 0.0 || startDrawTrunkPitch > 0.0;
  }

  /// Throws std::invalid_argument listing every problem.
  void validate() const {
    ProblemList p("StandUpTask");
    p.requirePositive("dt", dt);
    p.requirePositive("trial_seconds", trialSeconds);
    p.requirePositive("u_max", uMax);
    p.requireSize("start_angles", startAngles, 3, "angles (hip, knee, ankle)");
    p.requireAllFinite("start_angles", startAngles);
    if (!(seatHeight >= 0.0 && std::isfinite(seatHeight)))
      p.add("seat_height must be finite and >= 0 (0: the chair file's), got ", seatHeight);
    p.requireFinite("start_hip_x", startHipX);
    p.requireSize("start_target_offset", startTargetOffset, 3, "angles (hip, knee, ankle)");
    p.requireAllFinite("start_target_offset", startTargetOffset);
    p.requireFinite("start_trunk_pitch", startTrunkPitch);
    p.requirePositive("l_down", lDown);
    if (!(lStand > lDown && std::isfinite(lStand)))
      p.add("l_stand must be finite and > l_down = ", lDown, ", got ", lStand);
    p.requireFinite("height_weight", heightWeight);
    p.requireFinite("fall_reward", fallReward);
    p.requireFinite("step_bonus", stepBonus);
    p.requirePositive("max_forward_pitch", maxForwardPitch);
    p.requirePositive("max_backward_pitch", maxBackwardPitch);
    p.requirePositive("success_tolerance", successTolerance);
    p.requireSize("servo_kp", servoKp, 3, "gains (hip, knee, ankle)");
    p.requireSize("servo_kd", servoKd, 3, "gains (hip, knee, ankle)");
    for (double k : servoKp) p.requireNonNegative("servo_kp", k);
    for (double k : servoKd) p.requirePositive("servo_kd", k);
    for (const auto& [name, range] :
         {std::pair{"target_lower", &targetLower}, std::pair{"target_upper", &targetUpper}}) {
      if (!range->empty() && range->size() != 3)
        p.add(name, " must be empty (the joint limits) or hold 3 angles (hip, knee, ankle), got ",
              range->size());
      p.requireAllFinite(name, *range);
    }
    p.requireFinite("push_force", pushForce);
    p.requireNonNegative("push_start", pushStart);
    p.requireNonNegative("push_seconds", pushSeconds);
    p.requireNonNegative("start_draw_joint_angle", startDrawJointAngle);
    p.requireNonNegative("start_draw_seat_height", startDrawSeatHeight);
    p.requireNonNegative("start_draw_trunk_pitch", startDrawTrunkPitch);
    if (!(balanceSeconds >= 0.0 && balanceSeconds <= trialSeconds))
      p.add("balance_seconds must be in [0, trial_seconds = ", trialSeconds, "], got ",
            balanceSeconds);
    p.throwIfAny();
  }
};

/// The task of aegsbfn-standup's defaults: StandUpParams{} (the plain
/// model) with what the chapter leaves open chosen so that this model can
/// stand up (docs/standup.md, "The experiment's defaults"): the leaned
/// seated start, pressed onto the seat by a knee target 0.05 rad more
/// flexed than the posture (the stiff servos would otherwise hold the
/// posture just clear of the seat), servo kp 100 / kd 1 on all three pairs,
/// and no hip target past straight nor ankle target past -0.04 rad (the
/// middle of the band of still ankle targets that stand).
[[nodiscard]] inline StandUpParams standUpExperimentParams() {
  StandUpParams t;
  t.startAngles = {-2.0, 110.0 * std::numbers::pi / 180.0, -0.44};
  t.startTargetOffset = {0.0, 0.05, 0.0};
  t.servoKp = {100.0, 100.0, 100.0};
  t.servoKd = {1.0, 1.0, 1.0};
  t.targetUpper = {0.0, 2.094395, -0.04};
  return t;
}

/// Ranges of the perturbed evaluation starts (ours, not the paper's: its
/// start is one posture). Each quantity is drawn uniformly in [-range,
/// +range] around the base task's value; docs/standup.md gives the ranges
/// the program uses.
struct StandUpPerturbationParams {
  double jointAngle = 0.03;   ///< rad, on each start angle (hip, knee, ankle), drawn apart
  double seatHeight = 0.003;  ///< m, on the seat height
  double trunkPitch = 0.03;   ///< rad, on the start trunk pitch
  double pushForce = 1.0;     ///< N, the horizontal push on the trunk (sign drawn too)
  double pushStart = 5.0;     ///< s from the trial's start (the robot is up by then)
  double pushSeconds = 0.2;   ///< s

  void validate() const {
    ProblemList p("StandUpPerturbationParams");
    for (const auto& [name, v] :
         {std::pair{"joint_angle", jointAngle}, std::pair{"seat_height", seatHeight},
          std::pair{"trunk_pitch", trunkPitch}, std::pair{"push_force", pushForce}})
      p.requireNonNegative(name, v);
    p.requireNonNegative("push_start", pushStart);
    p.requireNonNegative("push_seconds", pushSeconds);
    p.throwIfAny();
  }
};

/// The task params of one perturbed start: base with the start angles, seat
/// height, trunk pitch and push drawn from rng within p's ranges (six
/// uniform draws in this order: hip, knee, ankle, seat, trunk, push). A
/// start angle is then clamped so that it and its start target (angle +
/// start_target_offset) stay within [lower, upper] (the task's target
/// range, StandUpTask::targetLower/targetUpper): the leaned start's hip
/// sits 0.007 rad inside its limit.
/// @param base the unperturbed task (its seat_height 0 means the chair
///        file's, which is read for the base height).
[[nodiscard]] inline StandUpParams perturbedStart(const StandUpParams& base,
                                                  const StandUpPerturbationParams& p,
                                                  RandomStream& rng, const Eigen::Vector3d& lower,
                                                  const Eigen::Vector3d& upper) {
  p.validate();
  StandUpParams t = base;
  for (std::size_t j = 0; j < 3 && j < t.startAngles.size(); ++j) {
    const Index i = Index(j);
    const double off = j < t.startTargetOffset.size() ? t.startTargetOffset[j] : 0.0;
    const double a = t.startAngles[j] + rng.uniform(-p.jointAngle, p.jointAngle);
    t.startAngles[j] =
        std::clamp(a, lower[i] - std::min(0.0, off),
                   std::max(lower[i] - std::min(0.0, off), upper[i] - std::max(0.0, off)));
  }
  const double seat = base.seatHeight > 0.0 ? base.seatHeight
                                            : ChairSeat::fromModel(readUrdf(base.chairUrdf)).height;
  t.seatHeight = seat + rng.uniform(-p.seatHeight, p.seatHeight);
  t.startTrunkPitch += rng.uniform(-p.trunkPitch, p.trunkPitch);
  t.pushForce = rng.uniform(-p.pushForce, p.pushForce);
  t.pushStart = p.pushStart;
  t.pushSeconds = p.pushSeconds;
  return t;
}

class StandUpTask {
 public:
  using State = Vector<double, 8>;
  using Action = Vector<double, 3>;

  using Params = StandUpParams;

  explicit StandUpTask(Params params = {})
      : params_(validated(std::move(params))),
        robot_(readUrdf(params_.robotUrdf)),
        chair_(ChairSeat::fromModel(readUrdf(params_.chairUrdf))) {
    if (params_.seatHeight > 0.0) chair_.height = params_.seatHeight;
    drawBase_ = params_;
    drawBase_.seatHeight = chair_.height;
    drawRanges_.jointAngle = params_.startDrawJointAngle;
    drawRanges_.seatHeight = params_.startDrawSeatHeight;
    drawRanges_.trunkPitch = params_.startDrawTrunkPitch;
    drawRanges_.pushForce = 0.0;
    nominal_ = makePlant(params_);
    plant_ = nominal_.get();
    const Eigen::Vector3d startTargets = startTargetsOf(*plant_);
    const Eigen::VectorXd& lo = plant_->lowerLimits();
    const Eigen::VectorXd& hi = plant_->upperLimits();
    lower_ = lo.head<3>();
    upper_ = hi.head<3>();
    narrowTargetRange(lo.head<3>(), hi.head<3>());
    for (Index j = 0; j < 3; ++j) {
      const double a = params_.startAngles[std::size_t(j)], t = startTargets[j];
      if (!(a >= lower_[j] && a <= upper_[j]))
        throwInvalidArgument("StandUpTask", "start_angles[", j, "] = ", a,
                             " rad is outside the target range [", lower_[j], ", ", upper_[j], "]");
      if (!(t >= lower_[j] && t <= upper_[j]))
        throwInvalidArgument("StandUpTask", "start_angles[", j, "] + start_target_offset[", j,
                             "] = ", t, " rad is outside the target range [", lower_[j], ", ",
                             upper_[j], "]");
    }
    maxSteps_ = static_cast<std::int64_t>(std::llround(params_.trialSeconds / params_.dt));
    balanceSteps_ = static_cast<std::int64_t>(std::llround(params_.balanceSeconds / params_.dt));
    pushFirstStep_ = static_cast<std::int64_t>(std::llround(params_.pushStart / params_.dt));
    pushEndStep_ =
        pushFirstStep_ + std::max<std::int64_t>(1, std::llround(params_.pushSeconds / params_.dt));
    restart();
  }

  /// The next trial's start: the settled seated posture of the params, or,
  /// for a learning trial with drawn starts (Params::drawsStarts() and not
  /// setEvaluation), a posture drawn from rng (perturbedStart's draws, no
  /// push) on which a fresh plant settles. Without drawn starts rng is unused.
  State reset(RandomStream& rng) {
    if (params_.drawsStarts() && !evaluation_) {
      drawn_ = makePlant(perturbedStart(drawBase_, drawRanges_, rng, lower_, upper_));
      plant_ = drawn_.get();
    } else {
      plant_ = nominal_.get();
    }
    restart();
    return state_;
  }

  /// Evaluation starts on (greedy episodes, replays) or off (learning
  /// trials); takes effect at the next reset. On, every trial starts from
  /// the params' own posture even when learning trials draw theirs.
  /// evaluateGreedy switches it on for its episodes. Returns the previous
  /// setting.
  bool setEvaluation(bool on) noexcept { return std::exchange(evaluation_, on); }
  /// The current trial's plant starts from a drawn posture.
  [[nodiscard]] bool drawnStart() const noexcept { return plant_ == drawn_.get(); }

  Transition<State> step(const Action& action) {
    AEGSBFN_ASSERT(status_ == StandUpStatus::Running, "StandUpTask::step after the trial ended");
    if (!action.allFinite()) {  // std::clamp would pass a NaN on to the targets
      ++steps_;
      status_ = StandUpStatus::NonFiniteAction;
      return refusedActionTransition(state_, params_.fallReward);
    }
    Eigen::Vector3d u;
    for (Index j = 0; j < 3; ++j) {
      u[j] = std::clamp(action[j], -params_.uMax, params_.uMax);
      if (u[j] != action[j]) ++actionClips_;
      absActionSum_ += std::abs(u[j]) / params_.uMax;
      const double t = targets_[j] + u[j];
      targets_[j] = std::clamp(t, lower_[j], upper_[j]);
      if (targets_[j] != t) ++targetClamps_;
    }
    if (params_.pushForce != 0.0) {
      if (steps_ == pushFirstStep_)
        plant_->setPush(0, Eigen::Vector3d(0.0, 0.0, 0.10),
                        Eigen::Vector3d(params_.pushForce, 0.0, 0.0));
      else if (steps_ == pushEndStep_)
        plant_->clearPush();
    }
    const HardwareStatus st = plant_->step(targets_);
    ++steps_;
    Transition<State> tr;
    if (!st) {
      status_ = StandUpStatus::SimFailed;
      failure_ = st.detail;
      tr.next = state_;
      tr.reward = params_.fallReward;
      tr.terminal = true;
      return tr;
    }
    obs_ = plant_->observe();
    state_ = stateOf(obs_);
    if (recorder_) recorder_->record(*plant_);
    tr.next = state_;
    noteObservation();
    if (isFall(obs_)) {
      status_ = StandUpStatus::Fell;
      tr.reward = params_.fallReward;
      tr.terminal = true;
      return tr;
    }
    standingSteps_ = onFeetAlone(obs_) ? standingSteps_ + 1 : 0;
    stats_.longestStanding = std::max(stats_.longestStanding, standingSteps_);
    tr.reward = heightReward(obs_.chestHeight);
    if (steps_ >= maxSteps_) {
      tr.truncated = true;
      status_ = standsAtEnd() ? StandUpStatus::Stood : StandUpStatus::TimedOut;
    }
    return tr;
  }

  /// The trial that just ended succeeded (see the file comment).
  [[nodiscard]] bool success() const noexcept { return status_ == StandUpStatus::Stood; }
  /// True once a step refused a non-finite action (the trial ended on it).
  [[nodiscard]] bool nonFiniteAction() const noexcept {
    return status_ == StandUpStatus::NonFiniteAction;
  }
  [[nodiscard]] std::string name() const { return "HOAP1-StandUp"; }

  /// The reward of a step that does not fall, at chest height y (m).
  [[nodiscard]] double heightReward(double y) const noexcept {
    return params_.stepBonus -
           params_.heightWeight * (params_.lStand - y) / (params_.lStand - params_.lDown);
  }
  /// The fall test on one observation.
  [[nodiscard]] bool isFall(const SagittalObservation& o) const noexcept {
    return o.otherOnFloor || o.chestHeight < params_.lDown ||
           o.trunkPitch > params_.maxForwardPitch || o.trunkPitch < -params_.maxBackwardPitch;
  }
  /// Standing on the feet alone: feet on the floor, nothing on the seat or
  /// on the floor but the feet.
  [[nodiscard]] static bool onFeetAlone(const SagittalObservation& o) noexcept {
    return o.feetOnFloor && !o.onSeat && !o.otherOnFloor;
  }
  /// The state vector of an observation.
  [[nodiscard]] static State stateOf(const SagittalObservation& o) {
    State s;
    s << o.angles[0], o.rates[0], o.angles[1], o.rates[1], o.angles[2], o.rates[2], o.trunkPitch,
        o.trunkPitchRate;
    return s;
  }

  /// Records every instant of each trial from the next reset on (TrajectoryRecorder
  /// columns: t, base pose, joint angles, contact flags); off: no recording.
  void setRecording(bool on) {
    if (on && !recorder_) recorder_.emplace(*plant_, std::size_t(maxSteps_ + 1));
    if (!on) recorder_.reset();
  }
  /// The current trial's recording, or null when recording is off.
  [[nodiscard]] const TrajectoryRecorder* recording() const noexcept {
    return recorder_ ? &*recorder_ : nullptr;
  }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] SagittalHumanoid& plant() noexcept { return *plant_; }
  [[nodiscard]] const SagittalHumanoid& plant() const noexcept { return *plant_; }
  [[nodiscard]] const SagittalObservation& observation() const noexcept { return obs_; }
  [[nodiscard]] const State& state() const noexcept { return state_; }
  [[nodiscard]] const Eigen::Vector3d& targets() const noexcept { return targets_; }
  [[nodiscard]] StandUpStatus status() const noexcept { return status_; }
  [[nodiscard]] const std::string& failureMessage() const noexcept { return failure_; }
  /// Control steps of the current trial.
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  /// The current trial's diagnostics (see StandUpTrialStats).
  [[nodiscard]] StandUpTrialStats trialStats() const noexcept {
    StandUpTrialStats s = stats_;
    if (steps_ > 0) s.meanAbsAction = absActionSum_ / (3.0 * double(steps_));
    return s;
  }
  /// How the trial ended (Running until it ends), from status() and the last observation.
  [[nodiscard]] StandUpOutcome outcome() const noexcept {
    switch (status_) {
      case StandUpStatus::Running:
        return StandUpOutcome::Running;
      case StandUpStatus::Stood:
        return StandUpOutcome::Stood;
      case StandUpStatus::TimedOut:
        return obs_.onSeat ? StandUpOutcome::Seated : StandUpOutcome::Up;
      case StandUpStatus::Fell:
        return obs_.trunkPitch < 0.0 ? StandUpOutcome::FellBackward : StandUpOutcome::FellForward;
      case StandUpStatus::SimFailed:
        return StandUpOutcome::SimFailed;
      case StandUpStatus::NonFiniteAction:
        return StandUpOutcome::NonFiniteAction;
    }
    return StandUpOutcome::Running;
  }
  /// Consecutive steps, up to now, standing on the feet alone.
  [[nodiscard]] std::int64_t standingSteps() const noexcept { return standingSteps_; }
  /// Action components clipped to +-uMax / targets clamped to the target
  /// range, since construction.
  [[nodiscard]] std::uint64_t actionClips() const noexcept { return actionClips_; }
  [[nodiscard]] std::uint64_t targetClamps() const noexcept { return targetClamps_; }
  /// The target range: the joint limits unless target_lower / target_upper
  /// narrow it.
  [[nodiscard]] const Eigen::Vector3d& targetLower() const noexcept { return lower_; }
  [[nodiscard]] const Eigen::Vector3d& targetUpper() const noexcept { return upper_; }

 private:
  static Params validated(Params p) {
    p.validate();
    return p;
  }

  /// A plant seated in p's start posture and settled there.
  [[nodiscard]] std::unique_ptr<SagittalHumanoid> makePlant(const Params& p) const {
    SagittalHumanoidOptions o;
    o.plant.controlStep = p.dt;
    o.plant.chair = chair_;
    if (p.seatHeight > 0.0) o.plant.chair.height = p.seatHeight;
    o.initialAngles = Eigen::Vector3d(p.startAngles.data());
    o.initialHipX = p.startHipX;
    o.initialTrunkPitch = p.startTrunkPitch;
    o.settleTargetOffset = Eigen::Vector3d(p.startTargetOffset.data());
    o.plant.gains.clear();
    for (std::size_t j = 0; j < 3; ++j)
      o.plant.gains.push_back({o.model.joints[j], {p.servoKp[j], p.servoKd[j]}});
    return std::make_unique<SagittalHumanoid>(robot_, std::move(o));
  }

  /// The servo targets a plant settled under and starts its trials with.
  [[nodiscard]] static Eigen::Vector3d startTargetsOf(const SagittalHumanoid& plant) {
    const SagittalHumanoidOptions& o = plant.sagittalOptions();
    return o.initialAngles + o.settleTargetOffset;
  }

  /// Applies target_lower / target_upper within the joint limits [lo, hi].
  void narrowTargetRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    ProblemList p("StandUpTask");
    const char* joint[3] = {"hip", "knee", "ankle"};
    for (std::size_t j = 0; j < 3; ++j) {
      const Index i = Index(j);
      if (!params_.targetLower.empty()) lower_[i] = params_.targetLower[j];
      if (!params_.targetUpper.empty()) upper_[i] = params_.targetUpper[j];
      if (lower_[i] < lo[i] || upper_[i] > hi[i])
        p.add("the ", joint[j], " target range [", lower_[i], ", ", upper_[i],
              "] must lie within the joint limits [", lo[i], ", ", hi[i], "]");
      if (!(lower_[i] < upper_[i]))
        p.add("the ", joint[j], " target range [", lower_[i], ", ", upper_[i], "] is empty");
    }
    p.throwIfAny();
  }

  void restart() {
    const HardwareStatus st = plant_->reset();
    if (!st) throw std::runtime_error("StandUpTask: plant reset failed: " + st.detail);
    targets_ = startTargetsOf(*plant_);
    obs_ = plant_->observe();
    state_ = stateOf(obs_);
    if (recorder_) {
      recorder_->clear();
      recorder_->record(*plant_);
    }
    steps_ = 0;
    standingSteps_ = 0;
    status_ = StandUpStatus::Running;
    failure_.clear();
    stats_ = StandUpTrialStats{};
    absActionSum_ = 0.0;
    stats_.maxChestHeight = obs_.chestHeight;
    stats_.maxTrunkPitch = stats_.minTrunkPitch = obs_.trunkPitch;
  }

  /// Adds the observation after step steps_ to the trial's diagnostics.
  void noteObservation() noexcept {
    stats_.maxChestHeight = std::max(stats_.maxChestHeight, obs_.chestHeight);
    stats_.maxTrunkPitch = std::max(stats_.maxTrunkPitch, obs_.trunkPitch);
    stats_.minTrunkPitch = std::min(stats_.minTrunkPitch, obs_.trunkPitch);
    if (!obs_.onSeat) {
      ++stats_.offSeatSteps;
      if (stats_.seatLeftStep < 0) stats_.seatLeftStep = steps_;
    }
  }

  [[nodiscard]] bool standsAtEnd() const noexcept {
    return onFeetAlone(obs_) &&
           std::abs(obs_.chestHeight - params_.lStand) <= params_.successTolerance &&
           standingSteps_ >= balanceSteps_;
  }

  Params params_;
  RobotModel robot_;
  ChairSeat chair_;  ///< the chair file's seat at the params' seat height
  /// What drawn starts are drawn around and within: the params with the
  /// seat height read, and the start_draw_* ranges (no push).
  Params drawBase_;
  StandUpPerturbationParams drawRanges_;
  std::unique_ptr<SagittalHumanoid> nominal_;  ///< settled in the params' posture
  std::unique_ptr<SagittalHumanoid> drawn_;    ///< the last drawn start's (or null)
  SagittalHumanoid* plant_ = nullptr;          ///< the current trial's: nominal_ or drawn_
  bool evaluation_ = false;
  std::optional<TrajectoryRecorder> recorder_;
  Eigen::Vector3d lower_, upper_;
  Eigen::Vector3d targets_ = Eigen::Vector3d::Zero();
  SagittalObservation obs_;
  State state_ = State::Zero();
  std::int64_t maxSteps_ = 0, balanceSteps_ = 0, steps_ = 0, standingSteps_ = 0;
  std::int64_t pushFirstStep_ = 0, pushEndStep_ = 0;
  StandUpStatus status_ = StandUpStatus::Running;
  std::string failure_;
  StandUpTrialStats stats_;
  double absActionSum_ = 0.0;
  std::uint64_t actionClips_ = 0, targetClamps_ = 0;
};

static_assert(Task<StandUpTask>, "StandUpTask must satisfy the Task concept");
static_assert(HasEvaluationStarts<StandUpTask>,
              "evaluateGreedy must see StandUpTask::setEvaluation (drawn learning starts)");

}  // namespace aegsbfn::examples
