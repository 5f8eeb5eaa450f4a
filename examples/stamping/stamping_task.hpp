// examples/stamping/stamping_task.hpp - StampingTask, the paper's second
// experiment (Kanoh & Itoh 2007, §4.2, eqs. 17-22): the 3-D 20-DOF HOAP-1
// plant (aegsbfn::HumanoidPlant) marks time: the feet move up and down by
// inverse kinematics from a gait template, and the learner moves the waist
// sideways to keep the balance.
//
// Action (1-D, m): u(t) = the change of p(t), the lateral (y, left > 0)
// position of the waist centre over the feet' midpoint (eq. 21); clipped to
// |u| <= uMax and p to |p| <= pMax (both counted).
// WaistZStampingTask (task.waist_z_action, ours; the chapter's future work)
// adds a second action, u_z(t) = the change of z(t), the waist's height
// offset from waistHeight: |u_z| <= uMax, z in [waistZMin, waistZMax]
// (both counted, the clip as an action clip, the range as zClamps).
// Motion: at each control step the template row of the next instant gives
// the support leg and the idle foot's height. The waist (pelvis, kept level
// and upright) is placed at (waistX, p, waistHeight) over the feet, the
// support sole on the floor at (0, +-footY, 0) and the idle sole at
// (0, +-footY, height). For each leg, eqs. 17-19 (the singularity-robust
// inverse, k0 0.01, w0 0.003; PositionIkSolver) solve the hip roll, hip
// pitch and knee that put the ankle where the sole needs it, from the waist
// to the idle foot and, for the support leg, the waist's place over its
// foot (with the pelvis level the two directions are one relation: the
// support foot -> waist transform is the inverse of waist -> foot); hip yaw
// stays 0, the ankle pitch keeps the sole parallel to the ground
// (-(hip pitch + knee)) and so does the ankle roll (-hip roll). The 12
// angles are the leg servo targets; the arms hold their hanging start.
// Every IK problem is counted (ikCounts()): a solve that did not converge
// (iteration limit, stall, unreachable), a solution in the singular region
// (manipulability < w0, where eq. 19 damps), a joint left on a limit.
//
// State (20-D, rad and rad/s; eq. 20): (right hip roll, left hip roll,
// right ankle roll, left ankle roll, trunk roll, right hip pitch, left hip
// pitch, right knee, left knee, trunk pitch), each angle followed by its
// rate; joint encoders and the chest IMU (roll > 0 leans right).
// PhaseStampingTask (task.observe_phase, ours) adds the template's gait
// phase phi at the current instant as sin(phi), cos(phi) (22-D; gaitPhases
// in stamping_gait.hpp): the 20 measured values do not tell the instant
// before a lift from the one after a step, where the template moves the
// waist opposite ways.
// Reward (a reading of eq. 22; docs/stamping.md):
//   r(t) = -rewardWeight |p(t) - p(0)|  while running (rewardWeight 20),
//   r(t) = fallReward (-20)             on the fall step;
// with rewardReference "template" (ours) the running reward is
// -rewardWeight |p(t) - p_ideal(t)|, p_ideal the template's lateral waist
// position at that instant.
// Fall (terminal): |trunk roll| > maxRoll or |trunk pitch| > maxPitch
// (0.5 rad each), a body other than the feet touches the floor, or the
// waist below minWaistHeight (0.15 m). Its direction: the larger of the two
// tilts relative to its bound; roll > 0 is "right", pitch > 0 "forward".
// Time limit: one step per template row (1790, 17.9 s) -> truncated; success() = the
// trial reached it without a fall. A non-finite action (NaN, +-inf) ends the
// trial before it reaches the plant: terminal, fallReward, outcome
// NonFiniteAction (a step in steps(); p, the IK and the plant untouched).
//
// Thread safety: one thread per object (the plant is not thread-safe).
#pragma once

#include <algorithm>
#include <array>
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
#include "aegsbfn/kinematics/hoap1_legs.hpp"
#include "aegsbfn/kinematics/position_ik_solver.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "aegsbfn/learning/actor_critic_params.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/simbody/humanoid_plant.hpp"
#include "aegsbfn/simbody/trajectory_recorder.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"
#include "stamping_gait.hpp"  // same folder (also for benchmarks/bench_plant.cpp)

namespace aegsbfn::examples {

/// How a stamping trial is going, or how it ended.
enum class StampingOutcome {
  Running,          ///< not ended yet
  Fell,             ///< terminal (see the file comment)
  Stamped,          ///< reached the end of the template without a fall
  SimFailed,        ///< the plant failed to integrate a step (treated as a fall)
  NonFiniteAction,  ///< the action was a NaN or an infinity (not sent to the plant)
};

[[nodiscard]] constexpr const char* toString(StampingOutcome o) noexcept {
  switch (o) {
    case StampingOutcome::Running:
      return "running";
    case StampingOutcome::Fell:
      return "fell";
    case StampingOutcome::Stamped:
      return "stamped";
    case StampingOutcome::SimFailed:
      return "sim_failed";
    case StampingOutcome::NonFiniteAction:
      return "non_finite_action";
  }
  return "unknown";
}

/// Which way a fall went (None while running or after a full trial).
enum class FallDirection { None, Left, Right, Forward, Backward };

[[nodiscard]] constexpr const char* toString(FallDirection d) noexcept {
  switch (d) {
    case FallDirection::None:
      return "none";
    case FallDirection::Left:
      return "left";
    case FallDirection::Right:
      return "right";
    case FallDirection::Forward:
      return "forward";
    case FallDirection::Backward:
      return "backward";
  }
  return "unknown";
}

/// IK problems, counted per leg solve (every step solves two).
struct IkCounts {
  std::uint64_t solves = 0;
  std::uint64_t notConverged = 0;  ///< iteration limit, stall or unreachable
  /// Manipulability below the singular bound (ikSingularW, a nearly
  /// straight knee) at the solution.
  std::uint64_t singular = 0;
  std::uint64_t jointLimit = 0;  ///< a hip/knee/ankle target on or clamped to a limit
  /// Solutions with w < w0, where eq. 19 damps the step (not a failure: with
  /// lengths in metres the leg's w is 1.1e-3 to 1.5e-3 in the whole
  /// stamping range, below the paper's w0 = 0.003).
  std::uint64_t damped = 0;

  [[nodiscard]] std::uint64_t failures() const noexcept {
    return notConverged + singular + jointLimit;
  }
  IkCounts& operator+=(const IkCounts& o) noexcept {
    solves += o.solves;
    notConverged += o.notConverged;
    singular += o.singular;
    jointLimit += o.jointLimit;
    damped += o.damped;
    return *this;
  }
};

/// Each IK counter with its key in summary.json and in a checkpoint's run counters.
inline constexpr std::array<std::pair<const char*, std::uint64_t IkCounts::*>, 5> kIkCountKeys{{
    {"ik_solves", &IkCounts::solves},
    {"ik_not_converged", &IkCounts::notConverged},
    {"ik_singular", &IkCounts::singular},
    {"ik_joint_limit", &IkCounts::jointLimit},
    {"ik_damped", &IkCounts::damped},
}};

/// What the current (or just finished) trial did.
struct StampingTrialStats {
  double pMin = 0.0, pMax = 0.0;  ///< m, range of p(t)
  /// m, per template step 1-12: the highest clearance of the idle foot's
  /// lowest sole point above the floor during its swing (0: not reached).
  std::array<double, 12> clearance{};
  IkCounts ik;
  std::uint64_t actionClips = 0, pClamps = 0;
  std::uint64_t zClamps = 0;      ///< z held at its range (the waist-z action only)
  double zMin = 0.0, zMax = 0.0;  ///< m, range of z(t) (0 without the waist-z action)
};

/// One row of the per-step log of a trial (for Figs. 15-16).
struct StampingStepLog {
  double t = 0.0;                  ///< s, after the step
  double p = 0.0;                  ///< m, the learner's waist position
  double pIdeal = 0.0;             ///< m, the template's
  double rightHipRoll = 0.0;       ///< rad, measured
  double rightHipRollIdeal = 0.0;  ///< rad, the template's
  double trunkRoll = 0.0;          ///< rad
  double clearance = 0.0;          ///< m, the idle foot's lowest sole point (0 in double support)
  double reward = 0.0;
  double waistZ = 0.0;  ///< m, the waist's height offset z (0 without the waist-z action)
};

/// Parameters of StampingTask (config keys task.*; docs/stamping.md).
struct StampingParams {
  std::string modelFile = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf";
  std::string gaitFile = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/stamping_gait.csv";
  /// Control period, s (the template's row spacing). The program sets it
  /// from agent.dt; the default is the learner's (the paper's 0.01 s).
  double dt = ActorCriticParams{}.dt;
  /// m per step, largest |u| (ours; the program's agent.u_max default is this).
  double uMax = 2.5e-3;
  double pMax = 0.07;           ///< m, largest |p|
  double waistHeight = 0.2216;  ///< m, pelvis (hip-joint line) above the floor
  /// m, pelvis forward of the ankles (ours: with 0 the robot, whose trunk
  /// COM is 27 mm behind the hip line, falls backward while stamping)
  double waistX = 0.01;
  double footY = 0.039;        ///< m, |y| of each sole under the hips
  double rewardWeight = 20.0;  ///< eq. 22 reading: r = -w |p - p(0)|
  /// What the running reward measures p against: "start", p(0) (the eq. 22
  /// reading), or "template", the template's ideal lateral waist position
  /// at the step's instant (ours: a tracking reward, docs/stamping.md).
  std::string rewardReference = "start";
  double fallReward = -20.0;
  /// Whether the state carries the gait phase (ours; PhaseStampingTask, 22-D).
  bool observePhase = false;
  /// Whether the waist's height is a second action (ours; WaistZStampingTask).
  bool waistZAction = false;
  /// m, the range of the waist's height offset z (the waist-z action; ours):
  /// down by up to 20 mm, the idle foot's peak height, and not up: above the
  /// crouch the support knee is all but straight (at +5 mm the IK gives
  /// singular solutions).
  double waistZMin = -0.02;
  double waistZMax = 0.0;
  double maxRoll = 0.5;          ///< rad
  double maxPitch = 0.5;         ///< rad
  double minWaistHeight = 0.15;  ///< m
  double k0 = 0.01;              ///< eq. 19
  double w0 = 0.003;             ///< eq. 19
  /// Manipulability (m^3) below which a solution counts as singular, a
  /// failure (ours: a tenth of w0; the crouch has 1.26e-3).
  double ikSingularW = 3e-4;
  /// N m / rad, the 12 leg servos (ours: with the plant's 60 the support
  /// hip and ankle roll give way under the body and the idle foot does not
  /// clear the floor; docs/stamping.md)
  double legKp = 150.0;
  double legKd = 0.5;  ///< N m s / rad

  /// Throws std::invalid_argument listing every problem.
  void validate() const {
    ProblemList p("StampingTask");
    if (modelFile.empty()) p.add("model_file must name a URDF file");
    if (gaitFile.empty()) p.add("gait_file must name a template CSV");
    p.requirePositive("dt", dt);
    p.requirePositive("u_max", uMax);
    p.requirePositive("p_max", pMax);
    if (!(waistHeight > 0.1 && waistHeight < 0.237))
      p.add("waist_height must be in (0.1, 0.237) m (the leg is 0.237 m), got ", waistHeight);
    if (!(waistZMin <= 0.0 && waistZMax >= 0.0))
      p.add("waist_z_min must be <= 0 <= waist_z_max, got ", waistZMin, " and ", waistZMax);
    else if (!(waistHeight + waistZMin > 0.1 && waistHeight + waistZMax < 0.237))
      p.add("waist_height + waist_z_min and + waist_z_max must be in (0.1, 0.237) m, got ",
            waistHeight + waistZMin, " and ", waistHeight + waistZMax);
    if (!(std::abs(waistX) < 0.05)) p.add("waist_x must be in (-0.05, 0.05) m, got ", waistX);
    if (!(footY > 0.0 && footY < 0.1)) p.add("foot_y must be in (0, 0.1) m, got ", footY);
    p.requireFinite("reward_weight", rewardWeight);
    if (rewardReference != "start" && rewardReference != "template")
      p.add("reward_reference must be start or template, got '", rewardReference, "'");
    p.requireFinite("fall_reward", fallReward);
    p.requirePositive("max_roll", maxRoll);
    p.requirePositive("max_pitch", maxPitch);
    p.requirePositive("min_waist_height", minWaistHeight);
    p.requireNonNegative("k0", k0);
    p.requirePositive("w0", w0);
    p.requirePositive("ik_singular_w", ikSingularW);
    p.requireNonNegative("leg_kp", legKp);
    p.requirePositive("leg_kd", legKd);
    p.throwIfAny();
  }
};

/// The IK of one leg (see the file comment): hip roll, hip pitch and knee
/// put the ankle at a point of the (level) pelvis frame; the ankle joints
/// keep the sole parallel to the ground.
class StampingLegIk {
 public:
  using Chain = SerialChain<3, double>;

  StampingLegIk(LegSide side, double k0, double w0, double singularW)
      : side_(side), solver_(makeChain(side), params(k0, w0)), singularW_(singularW) {
    const Hoap1LegLimitsDeg lim = hoap1LegLimitsDeg(side);
    for (int i = 0; i < 6; ++i) {
      lower_[i] = lim.lower[i] * std::numbers::pi / 180.0;
      upper_[i] = lim.upper[i] * std::numbers::pi / 180.0;
    }
  }

  /// Solves for the ankle at `ankle` (pelvis frame, m) from the previous
  /// solution; returns the 6 joint angles (yaw, roll, pitch, knee, ankle
  /// pitch, ankle roll), rad, within the limits, and counts into `counts`.
  Eigen::Matrix<double, 6, 1> solve(const Eigen::Vector3d& ankle, IkCounts& counts) {
    const auto r = solver_.solve(ankle, q_, ws_);
    ++counts.solves;
    if (!r.converged) ++counts.notConverged;
    // w at the returned angles (the solver's own is that of its last step,
    // and there is none when the warm start already meets the target).
    solver_.chain().computeJacobian(r.q, ws_);
    manipulability_ =
        SingularityRobustInverse<3, 3, double>::manipulability(ws_.jacobian().topRows<3>());
    if (manipulability_ < solver_.params().inverse.w0) ++counts.damped;
    if (manipulability_ < singularW_) ++counts.singular;
    q_ = r.q;
    Eigen::Matrix<double, 6, 1> q;
    q << 0.0, r.q[0], r.q[1], r.q[2], -(r.q[1] + r.q[2]), -r.q[0];
    bool limit = false;
    for (int i = 0; i < 6; ++i) {
      const double c = std::clamp(q[i], lower_[i], upper_[i]);
      if (c != q[i] || (i >= 1 && i <= 3 && (q[i] <= lower_[i] || q[i] >= upper_[i]))) limit = true;
      q[i] = c;
    }
    if (limit) ++counts.jointLimit;
    return q;
  }
  void setStart(const Eigen::Vector3d& q) { q_ = q; }
  /// The last solution (hip roll, hip pitch, knee), rad: the next solve's start.
  [[nodiscard]] const Eigen::Vector3d& solution() const noexcept { return q_; }
  /// w = sqrt(det(J J^T)) at the last solution, m^3.
  [[nodiscard]] double manipulability() const noexcept { return manipulability_; }
  [[nodiscard]] const Chain& chain() const noexcept { return solver_.chain(); }
  [[nodiscard]] LegSide side() const noexcept { return side_; }

  /// Hip roll (x), hip pitch (y), knee (y) from the pelvis; tip: the ankle.
  [[nodiscard]] static Chain makeChain(LegSide side) {
    const auto full = hoap1LegChain<double>(side, LegDirection::PelvisToFoot);
    const double y = (side == LegSide::Left ? 1.0 : -1.0) * Hoap1LegGeometry::hipHalfWidth;
    std::vector<Chain::Joint> j(3);
    for (int i = 0; i < 3; ++i) j[std::size_t(i)] = full.joints()[std::size_t(i + 1)];
    j[0].origin = Chain::Transform::Identity();
    j[0].origin.translation() = Eigen::Vector3d(0, y, 0);
    Chain::Transform tip = Chain::Transform::Identity();
    tip.translation() = Eigen::Vector3d(0, 0, -Hoap1LegGeometry::shank);
    return Chain(Chain::Transform::Identity(), std::move(j), tip);
  }

 private:
  static PositionIkParams params(double k0, double w0) {
    PositionIkParams p;
    p.inverse.k0 = k0;
    p.inverse.w0 = w0;
    p.maxIterations = 100;
    p.restarts = 2;
    return p;
  }

  LegSide side_;
  PositionIkSolver<3, double> solver_;
  double singularW_;
  double manipulability_ = 0.0;
  Chain::Workspace ws_ = solver_.chain().makeWorkspace();
  Eigen::Vector3d q_ = Eigen::Vector3d(0.0, -0.3, 0.8);
  double lower_[6]{}, upper_[6]{};
};

/// The stamping task; ObservePhase: the state adds the gait phase; WaistZ:
/// the waist's height is a second action (see the file comment). Use the
/// names StampingTask, PhaseStampingTask and WaistZStampingTask.
template <bool ObservePhase, bool WaistZ = false>
class BasicStampingTask {
 public:
  static constexpr int kStateDim = ObservePhase ? 22 : 20;
  static constexpr int kActionDim = WaistZ ? 2 : 1;
  using State = Vector<double, kStateDim>;
  using Action = Vector<double, kActionDim>;
  using Params = StampingParams;

  explicit BasicStampingTask(Params params = {})
      : params_(validated(std::move(params))),
        gait_(readStampingGait(params_.gaitFile, params_.dt)),
        phase_(ObservePhase ? phaseObservations(gait_) : std::vector<std::array<double, 2>>{}),
        legs_{StampingLegIk(LegSide::Right, params_.k0, params_.w0, params_.ikSingularW),
              StampingLegIk(LegSide::Left, params_.k0, params_.w0, params_.ikSingularW)} {
    const RobotModel model = readUrdf(params_.modelFile);
    // The start posture: the template's first row with p = 0.
    IkCounts startCounts;
    const auto q = legAngles(0, 0.0, 0.0, startCounts);
    if (startCounts.failures() > 0)
      throwInvalidArgument("StampingTask", "the start posture (waist_height ", params_.waistHeight,
                           " m, waist_x ", params_.waistX,
                           " m) has no IK solution within the limits");
    HumanoidPlantOptions o;
    o.plant.controlStep = params_.dt;
    o.plant.defaultGains = {params_.legKp, params_.legKd};  // the legs; the arms keep theirs
    for (int s = 0; s < 2; ++s)
      for (int i = 0; i < 6; ++i) o.posture.push_back({legName(s, i), q[std::size_t(s)][i]});
    plant_ = std::make_unique<HumanoidPlant>(model, std::move(o));
    const auto& names = plant_->jointNames();
    const auto find = [&](const std::string& n) {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == n) return Index(i);
      throwInvalidArgument("StampingTask", "model '", params_.modelFile, "' has no joint '", n,
                           "'");
    };
    for (int s = 0; s < 2; ++s)
      for (int i = 0; i < 6; ++i) legJoint_[std::size_t(s)][std::size_t(i)] = find(legName(s, i));
    const auto body = [&](const std::string& n) {
      for (Index b = 0; b < plant_->numBodies(); ++b)
        if (plant_->blueprint().bodies[std::size_t(b)].name == n) return b;
      throwInvalidArgument("StampingTask", "model '", params_.modelFile, "' has no body '", n, "'");
    };
    footBody_ = {body("r_foot_link"), body("l_foot_link")};
    plant_->targets(startTargets_);
    for (int s = 0; s < 2; ++s) startIk_[std::size_t(s)] = legs_[std::size_t(s)].solution();
    restart();
  }

  /// The start is deterministic (the settled crouch, p = 0); rng is unused.
  State reset(RandomStream& /*rng*/) {
    restart();
    return state_;
  }

  Transition<State> step(const Action& action) {
    AEGSBFN_ASSERT(outcome_ == StampingOutcome::Running,
                   "StampingTask::step after the trial ended");
    if (!action.allFinite()) {  // std::clamp would pass a NaN on to p and the IK
      ++steps_;
      outcome_ = StampingOutcome::NonFiniteAction;
      return refusedActionTransition(state_, params_.fallReward);
    }
    double u = std::clamp(action[0], -params_.uMax, params_.uMax);
    if (u != action[0]) ++stats_.actionClips;
    const double p = std::clamp(p_ + u, -params_.pMax, params_.pMax);
    if (p != p_ + u) ++stats_.pClamps;
    p_ = p;
    if constexpr (WaistZ) {
      const double uz = std::clamp(action[1], -params_.uMax, params_.uMax);
      if (uz != action[1]) ++stats_.actionClips;
      const double z = std::clamp(z_ + uz, params_.waistZMin, params_.waistZMax);
      if (z != z_ + uz) ++stats_.zClamps;
      z_ = z;
      stats_.zMin = std::min(stats_.zMin, z_);
      stats_.zMax = std::max(stats_.zMax, z_);
    }
    const std::size_t row = std::min<std::size_t>(std::size_t(steps_) + 1, gait_.size() - 1);
    const auto q = legAngles(row, p_, z_, stats_.ik);
    targets_ = startTargets_;
    for (int s = 0; s < 2; ++s)
      for (int i = 0; i < 6; ++i) {
        // The model's limits may be rounded inside the chain's (18 deg =
        // 0.314159 rad in the URDF): a target beyond them is refused.
        const Index j = legJoint_[std::size_t(s)][std::size_t(i)];
        targets_[j] =
            std::clamp(q[std::size_t(s)][i], plant_->lowerLimits()[j], plant_->upperLimits()[j]);
      }
    HardwareStatus st = plant_->setTargets(targets_);
    if (st) st = plant_->advance();
    ++steps_;
    stats_.pMin = std::min(stats_.pMin, p_);
    stats_.pMax = std::max(stats_.pMax, p_);
    Transition<State> tr;
    if (!st) {
      outcome_ = StampingOutcome::SimFailed;
      failure_ = st.detail;
      tr.next = state_;
      tr.reward = params_.fallReward;
      tr.terminal = true;
      return tr;
    }
    observe();
    if (recorder_) recorder_->record(*plant_);
    tr.next = state_;
    const GaitSample& g = gait_[row];
    double clearance = 0.0;
    if (g.support != Support::Double) {
      clearance = soleClearance(g.support == Support::Left ? 0 : 1);
      auto& c = stats_.clearance[std::size_t(std::clamp(g.step, 1, 12) - 1)];
      c = std::max(c, clearance);
    }
    if (isFall()) {
      outcome_ = StampingOutcome::Fell;
      direction_ = fallDirection();
      tr.reward = params_.fallReward;
      tr.terminal = true;
    } else {
      tr.reward = -params_.rewardWeight * std::abs(p_ - (trackTemplate_ ? g.waistY : p0_));
      if (steps_ >= std::int64_t(gait_.size())) {
        tr.truncated = true;
        outcome_ = StampingOutcome::Stamped;
      }
    }
    if (logging_)
      log_.push_back({double(steps_) * params_.dt, p_, g.waistY, angle(0, 1), g.hipRoll, imu_.roll,
                      clearance, tr.reward, z_});
    return tr;
  }

  /// The action that follows the template's ideal lateral motion (the
  /// scripted baseline): the change to the next row's waist_y, clipped (and
  /// z kept).
  [[nodiscard]] Action idealAction() const {
    const std::size_t row = std::min<std::size_t>(std::size_t(steps_) + 1, gait_.size() - 1);
    Action a = Action::Zero();
    a[0] = std::clamp(gait_[row].waistY - p_, -params_.uMax, params_.uMax);
    return a;
  }

  [[nodiscard]] bool success() const noexcept { return outcome_ == StampingOutcome::Stamped; }
  /// True once a step refused a non-finite action (the trial ended on it).
  [[nodiscard]] bool nonFiniteAction() const noexcept {
    return outcome_ == StampingOutcome::NonFiniteAction;
  }
  [[nodiscard]] std::string name() const { return "HOAP1-Stamping"; }

  /// The fall test on the current observation (see the file comment).
  [[nodiscard]] bool isFall() const {
    if (std::abs(imu_.roll) > params_.maxRoll || std::abs(imu_.pitch) > params_.maxPitch)
      return true;
    if (plant_->basePose()[2] < params_.minWaistHeight) return true;
    const ContactFlags f = plant_->contactFlags();
    for (Index b = 0; b < plant_->numBodies(); ++b)
      if (f.floor[std::size_t(b)] && b != footBody_[0] && b != footBody_[1]) return true;
    return false;
  }
  [[nodiscard]] FallDirection fallDirection() const noexcept {
    if (std::abs(imu_.roll) / params_.maxRoll >= std::abs(imu_.pitch) / params_.maxPitch)
      return imu_.roll > 0.0 ? FallDirection::Right : FallDirection::Left;
    return imu_.pitch > 0.0 ? FallDirection::Forward : FallDirection::Backward;
  }

  /// The lowest point of a foot's contact spheres above the floor, m
  /// (side 0 right, 1 left).
  [[nodiscard]] double soleClearance(int side) const {
    double low = 1e9;
    const Index body = footBody_[std::size_t(side)];
    const Eigen::Isometry3d x = plant_->bodyPose(body);
    for (const auto& s : plant_->blueprint().spheres)
      if (s.body == body) low = std::min(low, (x * s.station).z() - s.radius);
    return low;
  }

  /// The 12 leg angles (right then left, hip yaw ... ankle roll) for
  /// template row `row`, waist position p and height offset z, counting IK problems.
  std::array<Eigen::Matrix<double, 6, 1>, 2> legAngles(std::size_t row, double p, double z,
                                                       IkCounts& c) {
    const GaitSample& g = gait_[row];
    std::array<Eigen::Matrix<double, 6, 1>, 2> q;
    for (int s = 0; s < 2; ++s) {
      const double sign = s == 0 ? -1.0 : 1.0;
      const bool idle =
          (s == 0 && g.support == Support::Left) || (s == 1 && g.support == Support::Right);
      const double h = idle ? g.idleHeight : 0.0;
      const Eigen::Vector3d ankle(-params_.waistX, sign * params_.footY - p,
                                  h + Hoap1LegGeometry::ankleHeight - params_.waistHeight - z);
      q[std::size_t(s)] = legs_[std::size_t(s)].solve(ankle, c);
    }
    return q;
  }

  /// Records every instant of each trial from the next reset on
  /// (TrajectoryRecorder) and the per-step log; off: neither.
  void setRecording(bool on) {
    logging_ = on;
    if (on && !recorder_) recorder_.emplace(*plant_, gait_.size() + 1);
    if (!on) recorder_.reset();
  }
  [[nodiscard]] const TrajectoryRecorder* recording() const noexcept {
    return recorder_ ? &*recorder_ : nullptr;
  }
  [[nodiscard]] const std::vector<StampingStepLog>& stepLog() const noexcept { return log_; }

  [[nodiscard]] const Params& params() const noexcept { return params_; }
  [[nodiscard]] const std::vector<GaitSample>& gait() const noexcept { return gait_; }
  [[nodiscard]] HumanoidPlant& plant() noexcept { return *plant_; }
  [[nodiscard]] const HumanoidPlant& plant() const noexcept { return *plant_; }
  [[nodiscard]] const State& state() const noexcept { return state_; }
  [[nodiscard]] const ImuReading& imu() const noexcept { return imu_; }
  [[nodiscard]] double p() const noexcept { return p_; }
  /// m, the waist's height offset (0 without the waist-z action).
  [[nodiscard]] double waistZ() const noexcept { return z_; }
  [[nodiscard]] StampingOutcome outcome() const noexcept { return outcome_; }
  [[nodiscard]] FallDirection direction() const noexcept { return direction_; }
  [[nodiscard]] const std::string& failureMessage() const noexcept { return failure_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  /// Control steps of a full trial (one per template row: 1790, 17.9 s).
  [[nodiscard]] std::int64_t maxSteps() const noexcept { return std::int64_t(gait_.size()); }
  [[nodiscard]] const StampingTrialStats& trialStats() const noexcept { return stats_; }
  /// IK problems since construction (all trials).
  [[nodiscard]] IkCounts ikCounts() const noexcept {
    IkCounts c = ikTotal_;
    c += stats_.ik;
    return c;
  }
  /// Angle of leg joint i (0 yaw ... 5 ankle roll) of side s (0 right, 1 left), rad.
  [[nodiscard]] double angle(int s, int i) const {
    return q_[legJoint_[std::size_t(s)][std::size_t(i)]];
  }

 private:
  static Params validated(Params p) {
    p.validate();
    if (p.observePhase != ObservePhase)
      throwInvalidArgument("StampingTask", "observe_phase is ", p.observePhase ? "true" : "false",
                           " but this task's state is ", kStateDim,
                           "-D (the phase needs PhaseStampingTask, 22-D)");
    if (p.waistZAction != WaistZ)
      throwInvalidArgument("StampingTask", "waist_z_action is ", p.waistZAction ? "true" : "false",
                           " but this task's action is ", kActionDim,
                           "-D (the waist-z action needs WaistZStampingTask, 2-D)");
    return p;
  }
  /// sin and cos of the gait phase per template row, computed once.
  static std::vector<std::array<double, 2>> phaseObservations(const std::vector<GaitSample>& g) {
    std::vector<std::array<double, 2>> out;
    for (const double phi : gaitPhases(g)) out.push_back({std::sin(phi), std::cos(phi)});
    return out;
  }
  static std::string legName(int side, int i) {
    return std::string(side == 0 ? "r_" : "l_") + std::string(hoap1LegJointNames[i]);
  }

  void observe() {
    plant_->jointAngles(q_);
    plant_->jointRates(qd_);
    imu_ = plant_->imu();
    const auto j = [&](int s, int i) { return legJoint_[std::size_t(s)][std::size_t(i)]; };
    const Index idx[8] = {j(0, 1), j(1, 1), j(0, 5), j(1, 5), j(0, 2), j(1, 2), j(0, 3), j(1, 3)};
    for (int k = 0; k < 4; ++k) {
      state_[2 * k] = q_[idx[k]];
      state_[2 * k + 1] = qd_[idx[k]];
    }
    state_[8] = imu_.roll;
    state_[9] = imu_.rollRate;
    for (int k = 4; k < 8; ++k) {
      state_[2 * k + 2] = q_[idx[k]];
      state_[2 * k + 3] = qd_[idx[k]];
    }
    state_[18] = imu_.pitch;
    state_[19] = imu_.pitchRate;
    if constexpr (ObservePhase) {
      const auto& sc = phase_[std::min<std::size_t>(std::size_t(steps_), phase_.size() - 1)];
      state_[20] = sc[0];
      state_[21] = sc[1];
    }
  }

  void restart() {
    const HardwareStatus st = plant_->reset();
    if (!st) throw std::runtime_error("StampingTask: plant reset failed: " + st.detail);
    ikTotal_ += stats_.ik;
    stats_ = StampingTrialStats{};
    for (int s = 0; s < 2; ++s) legs_[std::size_t(s)].setStart(startIk_[std::size_t(s)]);
    p_ = p0_ = 0.0;
    z_ = 0.0;
    targets_ = startTargets_;
    steps_ = 0;
    observe();
    if (recorder_) {
      recorder_->clear();
      recorder_->record(*plant_);
    }
    log_.clear();
    outcome_ = StampingOutcome::Running;
    direction_ = FallDirection::None;
    failure_.clear();
  }

  Params params_;
  std::vector<GaitSample> gait_;
  std::vector<std::array<double, 2>> phase_;  ///< sin, cos of the phase per row (ObservePhase only)
  std::array<StampingLegIk, 2> legs_;
  std::array<Eigen::Vector3d, 2> startIk_;
  std::unique_ptr<HumanoidPlant> plant_;
  std::optional<TrajectoryRecorder> recorder_;
  bool logging_ = false;
  std::vector<StampingStepLog> log_;
  std::array<std::array<Index, 6>, 2> legJoint_{};
  std::array<Index, 2> footBody_{};
  Eigen::VectorXd startTargets_, targets_, q_, qd_;
  ImuReading imu_;
  State state_ = State::Zero();
  double p_ = 0.0, p0_ = 0.0;
  double z_ = 0.0;  ///< m, the waist's height offset (the waist-z action)
  bool trackTemplate_ = params_.rewardReference == "template";
  std::int64_t steps_ = 0;
  StampingOutcome outcome_ = StampingOutcome::Running;
  FallDirection direction_ = FallDirection::None;
  std::string failure_;
  StampingTrialStats stats_;
  IkCounts ikTotal_;
};

/// The paper's task: the 20-D state of eq. 20.
using StampingTask = BasicStampingTask<false>;
/// The state adds the gait phase (task.observe_phase, ours): 22-D.
using PhaseStampingTask = BasicStampingTask<true>;
/// The waist's height is a second action (task.waist_z_action, ours): 2-D actions.
using WaistZStampingTask = BasicStampingTask<false, true>;

static_assert(Task<StampingTask>, "StampingTask must satisfy the Task concept");
static_assert(Task<PhaseStampingTask>, "PhaseStampingTask must satisfy the Task concept");
static_assert(Task<WaistZStampingTask>, "WaistZStampingTask must satisfy the Task concept");

}  // namespace aegsbfn::examples
