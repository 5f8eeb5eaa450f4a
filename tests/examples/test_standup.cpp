// StandUpTask (examples/standup/standup_task.hpp) on the sagittal HOAP-1
// plant and the aegsbfn-standup program: the state is the plant's sensors,
// action clipping and target clamping, reward values, fall and success
// detection on scripted motions (the plant test's stand-up script succeeds,
// a backward and a forward fall and a sag onto the seat fail), standing
// still, the per-trial diagnostics (trialStats, outcome) on those
// motions, the run outputs (trials.csv too) and --resume.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "common/learning_program.hpp"
#include "preset_test_support.hpp"
#include "standup/standup_task.hpp"

namespace fs = std::filesystem;
using namespace aegsbfn;
using namespace aegsbfn::examples;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("aegsbfn-test-standup-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

/// Runs aegsbfn-standup; without the perturbed starts (20 fresh plants per
/// run) unless args ask for them.
int run(const std::string& args) {
  const std::string perturbed =
      args.find("--eval-perturbed") == std::string::npos ? " --eval-perturbed 0" : "";
  const std::string cmd =
      std::string(AEGSBFN_STANDUP_EXE) + " " + args + perturbed + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs aegsbfn-standup (in `cwd` when given) with stdout and stderr into
/// `log`; returns the exit status.
int runLogged(const std::string& args, const fs::path& log, const fs::path& cwd = {}) {
  const std::string cd = cwd.empty() ? "" : "cd " + cwd.string() + " && ";
  const std::string cmd = cd + std::string(AEGSBFN_STANDUP_EXE) + " " + args +
                          " --eval-perturbed 0 >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs aegsbfn-standup with `args` (seed, config) and `eval` (the --eval
/// flag) for 4 trials into `whole`, and for 2 trials into `resumed`, then
/// resumes `resumed` from its trial-2 checkpoint to trial 4; checkpoints
/// every 2 trials; every run must exit 0.
void runWholeAndResumed(const std::string& args, const std::string& eval, const fs::path& whole,
                        const fs::path& resumed) {
  const std::string common = " " + args + " " + eval + " --checkpoint-every 2 --out ";
  REQUIRE(run("--trials 4" + common + whole.string()) == 0);
  REQUIRE(run("--trials 2" + common + resumed.string()) == 0);
  REQUIRE(run("--trials 4 --extend-trials " + eval + " --config " +
              (resumed / "config.yaml").string() + " --resume " +
              (resumed / "checkpoints/checkpoint-0000000002.aegc").string() + " --out " +
              resumed.string()) == 0);
}

std::string fileText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> rowsWithoutTime(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  std::string line;
  for (int n = 0; std::getline(in, line); ++n) {
    if (n < 2) continue;
    std::stringstream ss(line);
    std::string cell, kept;
    for (int c = 0; std::getline(ss, cell, ','); ++c)
      if (c != 2) kept += cell + ",";
    rows.push_back(kept);
  }
  return rows;
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The scripted stand-up of tests/simbody/test_plant_sagittal.cpp (the
/// proof that a stand-up exists within the torque limits), as servo targets
/// at time t (s) from the seated targets: over 1 s the hip flexes to -2.0 rad
/// and the ankle to -0.44 rad; over the next 2 s knee and ankle extend to 0
/// while the hip keeps the trunk's pitch at lean (1 - s^2); then straight.
Eigen::Vector3d scriptedStandUp(double t, const Eigen::Vector3d& seated) {
  const Eigen::Vector3d lean(-2.0, seated[1], -0.44);
  const double a = std::clamp(t, 0.0, 1.0), s = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
  if (a < 1.0) return (1.0 - a) * seated + a * lean;
  const double pitch = -lean.sum() * (1.0 - s * s);
  const double knee = (1.0 - s) * lean[1], ankle = (1.0 - s) * lean[2];
  return {std::max(-pitch - knee - ankle, -2.0), knee, ankle};
}

/// The message of the std::invalid_argument a StandUpTask built from p
/// throws ("" if it builds).
std::string constructionError(const StandUpParams& p) {
  try {
    StandUpTask t(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

StandUpTask& seatedTask() {
  static StandUpTask task;
  return task;
}

}  // namespace

TEST_CASE("StandUpTask: the state is the plant's encoders and chest IMU", "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  StandUpTask::State s = task.reset(rng);
  for (int k = 0; k < 30; ++k) {
    Eigen::VectorXd q, u;
    task.plant().jointAngles(q);
    task.plant().jointRates(u);
    const ImuReading imu = task.plant().imu("chest_imu");
    for (int j = 0; j < 3; ++j) {
      CHECK(s[2 * j] == q[j]);
      CHECK(s[2 * j + 1] == u[j]);
    }
    CHECK(s[6] == imu.pitch);
    CHECK(s[7] == imu.pitchRate);
    CHECK(task.observation().chestHeight == imu.position.z());
    s = task.step(StandUpTask::Action(0.01, -0.01, 0.0)).next;
  }
}

TEST_CASE("StandUpTask: actions are clipped to u_max and targets to the joint limits",
          "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  task.reset(rng);
  const double uMax = std::numbers::pi / 36;
  const Eigen::Vector3d before = task.targets();
  const std::uint64_t clips = task.actionClips();
  task.step(StandUpTask::Action(1.0, -0.3, 0.01));
  CHECK(task.targets()[0] == Approx(before[0] + uMax).epsilon(1e-15));
  CHECK(task.targets()[1] == Approx(before[1] - uMax).epsilon(1e-15));
  CHECK(task.targets()[2] == Approx(before[2] + 0.01).epsilon(1e-15));
  CHECK(task.actionClips() == clips + 2);

  // The hip target starts 0.44 rad above its lower limit: 10 steps of -u_max reach it.
  task.reset(rng);
  const std::uint64_t clamps = task.targetClamps();
  for (int k = 0; k < 10 && task.status() == StandUpStatus::Running; ++k)
    task.step(StandUpTask::Action(-uMax, 0.0, 0.0));
  CHECK(task.targets()[0] == task.targetLower()[0]);
  CHECK(task.targetClamps() > clamps);
}

TEST_CASE("StandUpTask: a non-finite action ends the trial before it reaches the plant",
          "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const StandUpTask::Action& bad :
       {StandUpTask::Action(0.01, nan, 0.0), StandUpTask::Action(inf, 0.0, 0.0),
        StandUpTask::Action(0.0, 0.0, -inf), StandUpTask::Action(nan, nan, nan)}) {
    INFO(bad.transpose());
    task.reset(rng);
    for (int k = 0; k < 5; ++k)
      REQUIRE_FALSE(task.step(StandUpTask::Action(0.01, 0.0, 0.0)).terminal);
    const Eigen::Vector3d targets = task.targets();
    const StandUpTask::State state = task.state();
    const double time = task.plant().time();
    const std::uint64_t clips = task.actionClips(), clamps = task.targetClamps();
    const double meanAbs = task.trialStats().meanAbsAction;
    const auto tr = task.step(bad);
    CHECK(tr.terminal);
    CHECK_FALSE(tr.truncated);
    CHECK(tr.reward == task.params().fallReward);
    CHECK(tr.next == state);
    CHECK(task.status() == StandUpStatus::NonFiniteAction);
    CHECK(task.outcome() == StandUpOutcome::NonFiniteAction);
    CHECK(std::string(toString(task.outcome())) == "non_finite_action");
    CHECK_FALSE(task.success());
    CHECK(task.steps() == 6);
    CHECK(task.targets() == targets);    // no target moved
    CHECK(task.plant().time() == time);  // the plant was not stepped
    CHECK(task.state() == state);
    CHECK(task.actionClips() == clips);
    CHECK(task.targetClamps() == clamps);
    CHECK(task.trialStats().meanAbsAction == Approx(meanAbs * 5.0 / 6.0));  // a step of u = 0
  }
  // The next trial runs as any other.
  task.reset(rng);
  CHECK(task.status() == StandUpStatus::Running);
  CHECK_FALSE(task.step(StandUpTask::Action(0.01, 0.0, 0.0)).terminal);
  CHECK(task.plant().time() > 0.0);
}

TEST_CASE("StandUpTask: reward values", "[standup]") {
  StandUpTask& task = seatedTask();
  CHECK(task.heightReward(0.35) == Approx(0.0).margin(1e-15));
  CHECK(task.heightReward(0.20) == Approx(-1.0));
  CHECK(task.heightReward(0.275) == Approx(-0.5));
  CHECK(task.heightReward(0.38) == Approx(0.2));
  RandomStream rng(1);
  task.reset(rng);
  const auto tr = task.step(StandUpTask::Action::Zero());
  REQUIRE_FALSE(tr.terminal);
  // Seated, the chest is about 0.24 m high: about -0.75 per step.
  CHECK(tr.reward == Approx(-(0.35 - task.observation().chestHeight) / 0.15));
  CHECK(tr.reward < -0.6);
  CHECK(tr.reward > -0.9);

  StandUpParams bonus;
  bonus.stepBonus = 1.0;
  const StandUpTask shifted(bonus);
  CHECK(shifted.heightReward(0.35) == Approx(1.0));
  CHECK(shifted.heightReward(0.20) == Approx(0.0).margin(1e-15));
}

TEST_CASE("StandUpTask: a scripted fast extension falls backwards (failure)", "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  task.reset(rng);
  Transition<StandUpTask::State> tr;
  double absSum = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const StandUpTask::Action u(-task.targets());  // clipped: straight at u_max
    for (int j = 0; j < 3; ++j)
      absSum += std::min(std::abs(u[j]), std::numbers::pi / 36) / (std::numbers::pi / 36);
    tr = task.step(u);
    if (tr.terminal || tr.truncated) break;
  }
  INFO("ended after " << task.steps() << " steps, pitch " << task.observation().trunkPitch);
  CHECK(tr.terminal);
  CHECK(tr.reward == -20.0);
  CHECK(task.status() == StandUpStatus::Fell);
  CHECK(task.observation().trunkPitch < 0.0);
  CHECK_FALSE(task.success());
  CHECK(task.outcome() == StandUpOutcome::FellBackward);
  CHECK(task.trialStats().minTrunkPitch <= task.observation().trunkPitch);
  CHECK(task.trialStats().longestStanding < 200);
  CHECK(task.trialStats().meanAbsAction == Approx(absSum / (3.0 * double(task.steps()))));
}

TEST_CASE("StandUpTask: the scripted stand-up, as clipped actions, succeeds", "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  task.reset(rng);
  CHECK(task.outcome() == StandUpOutcome::Running);
  const double seatedChest = task.observation().chestHeight;
  const Eigen::Vector3d seated = task.targets();
  Transition<StandUpTask::State> tr;
  double largest = 0.0, highest = seatedChest, leanest = task.observation().trunkPitch;
  std::int64_t firstOff = -1, offSteps = 0;
  while (!(tr.terminal || tr.truncated)) {
    const StandUpTask::Action u(scriptedStandUp(0.01 * double(task.steps() + 1), seated) -
                                task.targets());
    largest = std::max(largest, u.cwiseAbs().maxCoeff());
    tr = task.step(u);
    highest = std::max(highest, task.observation().chestHeight);
    leanest = std::max(leanest, task.observation().trunkPitch);
    if (!task.observation().onSeat) {
      ++offSteps;
      if (firstOff < 0) firstOff = task.steps();
    }
  }
  const SagittalObservation& o = task.observation();
  INFO("ended after " << task.steps() << " steps (" << toString(task.status()) << "): chest "
                      << o.chestHeight << " pitch " << o.trunkPitch << ", standing for "
                      << task.standingSteps() << " steps, largest action " << largest);
  CHECK(largest < std::numbers::pi / 36);  // the script needs no clipping
  CHECK(tr.truncated);
  CHECK_FALSE(tr.terminal);
  CHECK(task.status() == StandUpStatus::Stood);
  CHECK(task.success());
  CHECK(task.standingSteps() >= 200);
  CHECK(std::abs(o.chestHeight - 0.35) <= 0.02);
  // the diagnostics follow the observations step by step
  const StandUpTrialStats& d = task.trialStats();
  CHECK(task.outcome() == StandUpOutcome::Stood);
  CHECK(d.maxChestHeight == highest);
  CHECK(d.maxChestHeight > seatedChest + 0.05);
  CHECK(d.maxTrunkPitch == leanest);
  CHECK(d.maxTrunkPitch > 0.3);  // the script leans forward first
  CHECK(d.seatLeftStep == firstOff);
  CHECK(d.seatLeftStep > 50);  // ... so it does not leave the seat at once
  CHECK(d.offSeatSteps == offSteps);
  CHECK(d.longestStanding == task.standingSteps());  // standing until the end
  CHECK(d.meanAbsAction > 0.0);
  CHECK(d.meanAbsAction < largest / (std::numbers::pi / 36));  // no step is at the bound
}

namespace {

/// From a seated start whose targets are `lean`, holds them for `holdSeconds`,
/// then extends knee and ankle to 0 over `extendSeconds` while the hip keeps
/// the trunk's lean at -(sum of lean) (1 - s^2) (the second part of
/// scriptedStandUp). Runs the whole trial.
void extendFrom(StandUpTask& task, const Eigen::Vector3d& lean, double holdSeconds,
                double extendSeconds) {
  Transition<StandUpTask::State> tr;
  while (!(tr.terminal || tr.truncated)) {
    const double t = 0.01 * double(task.steps() + 1);
    const double s = std::clamp((t - holdSeconds) / extendSeconds, 0.0, 1.0);
    const double pitch = -lean.sum() * (1.0 - s * s);
    const double knee = (1.0 - s) * lean[1], ankle = (1.0 - s) * lean[2];
    const Eigen::Vector3d target(std::max(-pitch - knee - ankle, -2.0), knee, ankle);
    tr = task.step(StandUpTask::Action(target - task.targets()));
  }
}

}  // namespace

// The leaned seated start of the stand-up variants in docs/reproducing.md
// (task.start_angles [-2.0, 1.9198622, -0.44]: the scripted stand-up's
// first second already done): it sits still, and the script's extension
// from there stands up.
TEST_CASE("StandUpTask: the leaned seated start sits still, and extending from it stands",
          "[standup]") {
  StandUpParams p;
  p.startAngles = {-2.0, 110.0 * std::numbers::pi / 180.0, -0.44};
  StandUpTask task(p);
  RandomStream rng(1);
  task.reset(rng);
  CHECK(task.observation().onSeat);
  CHECK(task.observation().trunkPitch > 0.4);  // leaned forward
  Transition<StandUpTask::State> tr;
  while (!(tr.terminal || tr.truncated)) tr = task.step(StandUpTask::Action::Zero());
  CHECK(task.outcome() == StandUpOutcome::Seated);
  CHECK(task.trialStats().seatLeftStep == -1);

  task.reset(rng);
  const Eigen::Vector3d lean = task.targets();  // a copy: the targets move
  extendFrom(task, lean, 0.5, 2.0);
  INFO("outcome " << toString(task.outcome()) << ", chest " << task.observation().chestHeight);
  CHECK(task.success());
}

// The program's default task (standUpExperimentParams: the leaned start
// pressed onto the seat, stiff servos, targets kept from passing the
// upright stance). With constant targets it sits on the seat for the whole
// trial. The script's extension stands; and an extension that keeps
// pushing every joint at the full u_max for the rest of the trial ends in
// the still stance at the range's corner instead of toppling backwards.
TEST_CASE(
    "StandUpTask (the program's defaults): seated on the loaded seat, and extending into the "
    "range's corner stands",
    "[standup]") {
  const StandUpParams p = standUpExperimentParams();
  StandUpTask task(p);
  CHECK(task.targetUpper() == Eigen::Vector3d(0.0, 2.094395, -0.04));
  RandomStream rng(1);
  task.reset(rng);
  CHECK(task.observation().onSeat);
  CHECK(task.observation().feetOnFloor);
  CHECK(task.observation().trunkPitch > 0.4);  // leaned forward
  CHECK(task.targets() ==
        Eigen::Vector3d(p.startAngles[0], p.startAngles[1] + 0.05, p.startAngles[2]));
  Transition<StandUpTask::State> tr;
  int onSeat = 0;
  while (!(tr.terminal || tr.truncated)) {
    tr = task.step(StandUpTask::Action::Zero());
    onSeat += task.observation().onSeat;
  }
  CHECK(onSeat == 1000);
  CHECK(task.outcome() == StandUpOutcome::Seated);
  CHECK_FALSE(task.success());

  task.reset(rng);
  const Eigen::Vector3d lean = task.targets();
  extendFrom(task, lean, 0.5, 2.0);
  INFO("extension: " << toString(task.outcome()) << ", chest " << task.observation().chestHeight);
  CHECK(task.success());

  // After the scripted rise (3 s), every target pushed towards extension at
  // u_max each step: the targets stop at (0, 0, -0.04) and it keeps standing.
  task.reset(rng);
  const Eigen::Vector3d seated = task.targets();
  tr = {};
  const double uMax = std::numbers::pi / 36;
  while (!(tr.terminal || tr.truncated)) {
    const double t = 0.01 * double(task.steps() + 1);
    const StandUpTask::Action u =
        t <= 3.0 ? StandUpTask::Action(scriptedStandUp(t, seated) - task.targets())
                 : StandUpTask::Action(uMax, -uMax, uMax);
    tr = task.step(u);
  }
  INFO("pushed: " << toString(task.outcome()) << ", targets " << task.targets().transpose());
  CHECK(task.targets().isApprox(Eigen::Vector3d(0.0, 0.0, -0.04)));
  CHECK(task.success());
}

// Why the defaults hold an offset: with the targets equal to the posture,
// the kp-100 servos carry the leaned seated posture themselves. It settles
// with the buttocks at the seat's height but the seat unloaded (the
// seat-off instant of a sit-to-stand; with the plant's gains the same
// posture rests on the seat), and with constant targets it holds that
// crouch for the whole trial, grazing the seat on a few steps (2 of 1000).
TEST_CASE("StandUpTask: without a start target offset the stiff-servo robot hovers over the seat",
          "[standup]") {
  StandUpParams p = standUpExperimentParams();
  p.startTargetOffset = {0.0, 0.0, 0.0};
  StandUpTask task(p);
  RandomStream rng(1);
  task.reset(rng);
  CHECK_FALSE(task.observation().onSeat);
  CHECK(task.observation().feetOnFloor);
  CHECK(task.targets() == Eigen::Vector3d(p.startAngles.data()));
  StandUpParams soft = p;
  soft.servoKp = StandUpParams{}.servoKp;
  soft.servoKd = StandUpParams{}.servoKd;
  StandUpTask onSeat(soft);
  onSeat.reset(rng);
  CHECK(onSeat.observation().onSeat);  // the plant's gains: it sits on the seat
  CHECK(std::abs(task.observation().chestHeight - onSeat.observation().chestHeight) < 0.003);
  Transition<StandUpTask::State> tr;
  int seatSteps = 0;
  while (!(tr.terminal || tr.truncated)) {
    tr = task.step(StandUpTask::Action::Zero());
    seatSteps += task.observation().onSeat;
  }
  CHECK(seatSteps < 10);  // against 1000 of 1000 with the offset
  CHECK(task.outcome() == StandUpOutcome::Up);
  CHECK_FALSE(task.success());  // the crouch is no stand
  CHECK(task.observation().chestHeight < 0.26);

  StandUpParams bad = standUpExperimentParams();
  bad.startTargetOffset = {-0.05, 0.0, 0.0};  // the hip target would pass its limit, -2.007
  CHECK_THROWS_WITH(StandUpTask(bad),
                    Catch::Contains("start_angles[0] + start_target_offset[0] = ") &&
                        Catch::Contains("is outside the target range"));
  bad.startTargetOffset = {0.0, 0.05};
  CHECK_THROWS_WITH(StandUpTask(bad), Catch::Contains("start_target_offset must hold 3 angles"));
}

// The crouch the learner tends to settle in (hip at its flexion limit, knee
// at its limit, ankle dorsiflexed near its limit: the feet drawn far back)
// is a dead end for the same extension: the centre of mass is too far
// forward, and it falls forward off the seat.
TEST_CASE("StandUpTask: extending from a deep crouch with the feet far back falls forward",
          "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  for (double extend : {1.0, 2.0, 3.0}) {
    task.reset(rng);
    const Eigen::Vector3d seated = task.targets(), crouch(-2.0, 2.09, -1.03);
    Transition<StandUpTask::State> tr;
    while (!(tr.terminal || tr.truncated) && task.steps() < 200) {  // 1 s into the crouch, 1 s hold
      const double a = std::min(0.01 * double(task.steps() + 1), 1.0);
      tr = task.step(StandUpTask::Action((1.0 - a) * seated + a * crouch - task.targets()));
    }
    REQUIRE(task.status() == StandUpStatus::Running);
    REQUIRE(task.observation().onSeat);  // the crouch itself is seated
    extendFrom(task, crouch, 2.0, extend);
    INFO("extension over " << extend << " s: " << toString(task.outcome()));
    CHECK(task.outcome() == StandUpOutcome::FellForward);
  }
}

TEST_CASE("StandUpTask: the scripted stand-up followed by a deep bow falls forward (failure)",
          "[standup]") {
  StandUpTask& task = seatedTask();
  RandomStream rng(1);
  task.reset(rng);
  const Eigen::Vector3d seated = task.targets();
  Transition<StandUpTask::State> tr;
  while (!(tr.terminal || tr.truncated)) {
    const double t = 0.01 * double(task.steps() + 1);
    // Stands up (3 s), holds 1 s, then bends the hip to its flexion limit at u_max per step.
    const Eigen::Vector3d target =
        t < 4.0 ? scriptedStandUp(t, seated) : Eigen::Vector3d(task.targetLower()[0], 0.0, 0.0);
    tr = task.step(StandUpTask::Action(target - task.targets()));
  }
  INFO("ended after " << task.steps() << " steps, pitch " << task.observation().trunkPitch);
  CHECK(tr.terminal);
  CHECK(tr.reward == -20.0);
  CHECK(task.status() == StandUpStatus::Fell);
  CHECK(task.steps() > 400);
  CHECK(task.observation().trunkPitch > 0.0);
  CHECK_FALSE(task.success());
  CHECK(task.outcome() == StandUpOutcome::FellForward);
  CHECK(task.trialStats().seatLeftStep > 0);
  CHECK(task.trialStats().longestStanding >= 100);  // stood about a second before the bow
  CHECK(task.trialStats().maxTrunkPitch >= task.observation().trunkPitch);
}

// Started standing and holding the posture. Not the straight pose (targets
// 0): under gravity the servos (kp 40/40/30 N m/rad, lumped pairs) give way
// by about +0.03, +0.04, +0.07 rad at hip, knee and ankle, which tilts the
// body back ~0.14 rad, the centre of mass passes the heel and the robot falls
// backwards 0.75 s after the 1 s settle (docs/standup.md). An ankle held 0.04
// rad dorsiflexed (2.3 deg forward) stands.
TEST_CASE("StandUpTask: standing still for the whole trial succeeds", "[standup]") {
  StandUpParams p;
  p.startAngles = {0.0, 0.0, -0.04};
  p.startHipX = 0.05;
  StandUpTask standing(p);
  RandomStream rng(1);
  standing.reset(rng);
  Transition<StandUpTask::State> tr;
  for (int k = 0; k < 1001 && !(tr.terminal || tr.truncated); ++k)
    tr = standing.step(StandUpTask::Action::Zero());
  INFO("chest " << standing.observation().chestHeight << " pitch "
                << standing.observation().trunkPitch << " outcome " << toString(standing.status()));
  CHECK(tr.truncated);
  CHECK(standing.steps() == 1000);
  CHECK(standing.standingSteps() == 1000);
  CHECK(std::abs(tr.reward) < 0.02);
  CHECK(standing.success());
  CHECK(standing.outcome() == StandUpOutcome::Stood);
  CHECK(standing.trialStats().seatLeftStep == 1);  // never on the seat
  CHECK(standing.trialStats().offSeatSteps == 1000);
  CHECK(standing.trialStats().longestStanding == 1000);
}

TEST_CASE("StandUpTask: a standing robot that sags back onto the seat does not succeed",
          "[standup]") {
  // Straight targets are just past the balance edge (see above): it sits down backwards.
  StandUpParams p;
  p.startAngles = {0.0, 0.0, 0.0};
  p.startHipX = 0.05;
  StandUpTask sagging(p);
  RandomStream rng(1);
  sagging.reset(rng);
  Transition<StandUpTask::State> tr;
  for (int k = 0; k < 1001 && !(tr.terminal || tr.truncated); ++k)
    tr = sagging.step(StandUpTask::Action::Zero());
  INFO("after " << sagging.steps() << " steps: chest " << sagging.observation().chestHeight
                << " pitch " << sagging.observation().trunkPitch);
  CHECK(tr.terminal);
  CHECK(sagging.status() == StandUpStatus::Fell);
  CHECK(sagging.observation().trunkPitch < 0.0);
  CHECK_FALSE(sagging.success());
  CHECK(sagging.outcome() == StandUpOutcome::FellBackward);
}

TEST_CASE("StandUpTask: sitting still for the whole trial times out without success", "[standup]") {
  RandomStream rng(1);
  Transition<StandUpTask::State> tr;
  StandUpTask& seated = seatedTask();
  seated.reset(rng);
  tr = {};
  while (!(tr.terminal || tr.truncated)) tr = seated.step(StandUpTask::Action::Zero());
  CHECK(tr.truncated);
  CHECK(seated.status() == StandUpStatus::TimedOut);
  CHECK_FALSE(seated.success());
  CHECK(seated.outcome() == StandUpOutcome::Seated);
  CHECK(seated.trialStats().seatLeftStep == -1);
  CHECK(seated.trialStats().offSeatSteps == 0);
  CHECK(seated.trialStats().longestStanding == 0);
  CHECK(seated.trialStats().maxChestHeight < seated.observation().chestHeight + 0.005);
  CHECK(seated.trialStats().maxTrunkPitch - seated.trialStats().minTrunkPitch < 0.02);
  CHECK(seated.trialStats().meanAbsAction == 0.0);
}

TEST_CASE("ValueScaledLowPassNoise: off it is LowPassNoise, on it shrinks with the value",
          "[standup][noise]") {
  using aegsbfn::ValueScaledLowPassNoise;
  LowPassNoise plain(LowPassNoise::Params{0.7, 0.1}, 0.01);
  ValueScaledLowPassNoise off(ValueScaledLowPassNoise::Params{{0.7, 0.1}}, 0.01);
  ValueScaledLowPassNoise::Params p{{0.7, 0.1}};
  p.v0 = -6.0;
  p.v1 = 0.0;
  p.minScale = 0.1;
  ValueScaledLowPassNoise on(p, 0.01);
  CHECK_FALSE(off.scaled());
  CHECK(on.scaled());
  CHECK(on.scale(-10.0) == 1.0);
  CHECK(on.scale(-6.0) == 1.0);
  CHECK(on.scale(-3.0) == Approx(0.5));
  CHECK(on.scale(-0.3) == 0.1);  // floor
  CHECK(on.scale(5.0) == 0.1);
  RandomStream ra(5), rb(5), rc(5);
  plain.beginTrial(3);
  off.beginTrial(3);
  on.beginTrial(3);
  Eigen::Vector3d a, b, c;
  for (int k = 0; k < 50; ++k) {
    const double v = -8.0 + 0.2 * k;  // from full noise to the floor
    plain.sample(ra, v, a);
    off.sample(rb, v, b);
    on.sample(rc, v, c);
    CHECK(b == a);  // bit for bit
    CHECK(off.state() == plain.state());
    for (int j = 0; j < 3; ++j) CHECK(c[j] == Approx(a[j] * on.scale(v)).epsilon(1e-15));
    CHECK(on.state() == plain.state());  // the filter runs unscaled
  }
  ValueScaledLowPassNoise::Params bad{{0.7, 0.1}};
  bad.minScale = 1.5;
  bad.lowPass.tau = -1.0;
  try {
    ValueScaledLowPassNoise n(bad, 0.01);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK(m.find("min_scale must be in [0, 1]") != std::string::npos);
    CHECK(m.find("tau") != std::string::npos);
  }
}

TEST_CASE("StandUpTask: the target range is the joint limits unless narrowed", "[standup]") {
  StandUpTask& seated = seatedTask();
  CHECK(seated.targetLower() == seated.plant().lowerLimits().head<3>());
  CHECK(seated.targetUpper() == seated.plant().upperLimits().head<3>());

  // Standing, with no hip or ankle target past straight: pushing them
  // further clamps at 0 and counts the clamps; the knee keeps its limits.
  StandUpParams p;
  p.startAngles = {0.0, 0.0, -0.04};
  p.startHipX = 0.05;
  p.targetUpper = {0.0, 2.094395, 0.0};
  StandUpTask task(p);
  RandomStream rng(1);
  task.reset(rng);
  CHECK(task.targetUpper() == Eigen::Vector3d(0.0, 2.094395, 0.0));
  CHECK(task.targetLower() == task.plant().lowerLimits().head<3>());
  const double uMax = std::numbers::pi / 36;
  task.step(StandUpTask::Action(uMax, 0.01, uMax));
  CHECK(task.targets()[0] == 0.0);
  CHECK(task.targets()[1] == Approx(0.01).epsilon(1e-15));
  CHECK(task.targets()[2] == 0.0);
  CHECK(task.targetClamps() == 2);
}

TEST_CASE("StandUpTask: stiffer servos sag less under the body's weight", "[standup]") {
  // Standing still on constant targets (as in "standing still ... succeeds"),
  // each joint gives way under gravity by about torque / kp.
  const auto sagAfterOneSecond = [](double kp, double kd) {
    StandUpParams p;
    p.startAngles = {0.0, 0.0, -0.04};
    p.startHipX = 0.05;
    if (kp > 0.0) {
      p.servoKp = {kp, kp, kp};
      p.servoKd = {kd, kd, kd};
    }
    StandUpTask task(p);
    RandomStream rng(1);
    task.reset(rng);
    for (int k = 0; k < 100; ++k) task.step(StandUpTask::Action::Zero());
    REQUIRE(task.status() == StandUpStatus::Running);
    return Eigen::Vector3d(task.state()[0] - task.targets()[0], task.state()[2] - task.targets()[1],
                           task.state()[4] - task.targets()[2]);
  };
  const Eigen::Vector3d soft = sagAfterOneSecond(0.0, 0.0);  // the defaults, kp 40 / 40 / 30
  const Eigen::Vector3d stiff = sagAfterOneSecond(100.0, 1.0);
  INFO("sag (rad) with the default gains " << soft.transpose() << ", with kp 100 "
                                           << stiff.transpose());
  CHECK(std::abs(soft[1]) > 0.005);  // the knee visibly gives way ...
  for (Index j = 0; j < 3; ++j)
    CHECK(std::abs(stiff[j]) < 0.6 * std::abs(soft[j]));  // ... less when stiffer
}

TEST_CASE("StandUpTask: the foot, not the servo stiffness, sets which still stances stand",
          "[standup]") {
  // Straight hip and knee, a constant ankle target: docs/standup.md
  // ("Servo gains and target range") gives the measured band; its edges here.
  const auto outcome = [](double ankle, double kp, double kd) {
    StandUpParams p;
    p.startAngles = {0.0, 0.0, ankle};
    p.startHipX = 0.05;
    p.servoKp = {kp, kp, kp};
    p.servoKd = {kd, kd, kd};
    StandUpTask task(p);
    RandomStream rng(1);
    task.reset(rng);
    Transition<StandUpTask::State> tr;
    while (!(tr.terminal || tr.truncated)) tr = task.step(StandUpTask::Action::Zero());
    return task.outcome();
  };
  for (const auto& [kp, kd] : {std::pair{40.0, 1.0}, std::pair{100.0, 1.0}}) {
    INFO("kp " << kp);
    CHECK(outcome(-0.10, kp, kd) == StandUpOutcome::Stood);
    CHECK(outcome(0.0, kp, kd) == StandUpOutcome::Stood);
    CHECK(outcome(-0.12, kp, kd) == StandUpOutcome::FellForward);
  }
  CHECK(outcome(0.02, 40.0, 1.0) == StandUpOutcome::FellBackward);
  CHECK(outcome(0.02, 100.0, 1.0) == StandUpOutcome::Stood);
  CHECK(outcome(0.04, 100.0, 1.0) == StandUpOutcome::FellBackward);
}

TEST_CASE("StandUpTask: bad parameters are listed in one message", "[standup]") {
  StandUpParams p;
  p.startAngles = {0.0, 1.0};
  p.lStand = 0.1;
  p.balanceSeconds = 20.0;
  p.stepBonus = std::nan("");
  try {
    StandUpTask t(p);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK(m.find("start_angles must hold 3 angles") != std::string::npos);
    CHECK(m.find("l_stand must be finite and > l_down") != std::string::npos);
    CHECK(m.find("balance_seconds must be in [0, trial_seconds") != std::string::npos);
    CHECK(m.find("step_bonus must be finite") != std::string::npos);
  }

  StandUpParams g;
  g.servoKp = {40.0, 40.0};
  g.servoKd = {1.0, 0.0, 1.0};
  g.targetLower = {0.0};
  {
    const std::string m = constructionError(g);
    REQUIRE_FALSE(m.empty());
    CHECK(m.find("servo_kp must hold 3 gains") != std::string::npos);
    CHECK(m.find("servo_kd must be finite and > 0, got 0") != std::string::npos);
    CHECK(m.find("target_lower must be empty (the joint limits) or hold 3 angles") !=
          std::string::npos);
  }

  // Ranges are checked against the joint limits once the model is read.
  StandUpParams r;
  r.targetUpper = {0.0, 2.5, 0.0};   // the knee's limit is 2.094
  r.targetLower = {-2.0, 0.0, 0.5};  // the ankle's range would be [0.5, 0]
  {
    const std::string m = constructionError(r);
    REQUIRE_FALSE(m.empty());
    CHECK(m.find("the knee target range [0, 2.5] must lie within the joint limits") !=
          std::string::npos);
    CHECK(m.find("the ankle target range [0.5, 0] is empty") != std::string::npos);
  }
  StandUpParams s;
  s.targetUpper = {-1.8, 2.094395, 0.0};  // the seated start has the hip at -pi/2
  CHECK_THROWS_WITH(StandUpTask(s), Catch::Contains("start_angles[0] = ") &&
                                        Catch::Contains("is outside the target range"));
}

TEST_CASE("aegsbfn-standup: the shipped presets load and run", "[standup][program]") {
  const fs::path presets = fs::path(__FILE__).parent_path() / "../../examples/standup/presets";
  REQUIRE(fs::is_directory(presets));
  int n = 0;
  for (const auto& entry : fs::directory_iterator(presets)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    const fs::path out = freshDir("preset-" + entry.path().stem().string());
    INFO(entry.path().string());
    CHECK(run("--trials 2 --eval 0 --config " + entry.path().string() + " --out " + out.string()) ==
          0);
    // the run's resolved config holds every key the preset sets, with its value
    aegsbfn::test::checkPresetResolved(entry.path(), out / "config.yaml");
    fs::remove_all(out);
  }
  CHECK(n >= 1);
}

TEST_CASE("aegsbfn-standup: a short run writes every output, --resume continues it",
          "[standup][program]") {
  const fs::path a = freshDir("a"), b = freshDir("b");
  REQUIRE(run("--trials 4 --seed 7 --eval 1 --checkpoint-every 2 --out " + a.string()) == 0);
  for (const char* f : {"monitor.csv", "config.yaml", "summary.json", "trajectory-trial-00001.csv",
                        "trajectory-trial-00004.csv", "checkpoints/checkpoint-0000000002.aegc",
                        "checkpoints/checkpoint-0000000004.aegc"})
    CHECK(fs::exists(a / f));
  const YAML::Node s = YAML::LoadFile((a / "summary.json").string());
  CHECK(s["program"].as<std::string>() == "aegsbfn-standup");
  CHECK(s["trials"].as<int>() == 4);
  CHECK(s["seed"].as<int>() == 7);
  CHECK(s["actor_units"].as<int>() > 0);
  CHECK(s["critic_units"].as<int>() > 0);
  CHECK(s["success_rate_last_100"].as<double>() >= 0.0);
  CHECK(s["first_success_trial"].IsNull());
  CHECK(rowsWithoutTime(a / "monitor.csv").size() == 4);
  const std::vector<std::string> trials = lines(a / "trials.csv");
  REQUIRE(trials.size() == 5);
  CHECK(trials[0].rfind("trial,outcome,steps,max_chest_height,seat_left_s,", 0) == 0);
  for (std::size_t k = 1; k < trials.size(); ++k) {
    INFO(trials[k]);
    CHECK(std::count(trials[k].begin(), trials[k].end(), ',') ==
          std::count(trials[0].begin(), trials[0].end(), ','));
    CHECK(trials[k].rfind(std::to_string(k) + ",", 0) == 0);
    const std::string outcome = trials[k].substr(trials[k].find(',') + 1);
    CHECK((outcome.rfind("fell_", 0) == 0 || outcome.rfind("seated,", 0) == 0 ||
           outcome.rfind("up,", 0) == 0 || outcome.rfind("stood,", 0) == 0 ||
           outcome.rfind("sim_failed,", 0) == 0));
  }

  // b runs 3 trials, then goes back to the checkpoint at 2: both logs are cut back
  REQUIRE(run("--trials 3 --seed 7 --eval 1 --checkpoint-every 2 --out " + b.string()) == 0);
  REQUIRE(lines(b / "trials.csv").size() == 4);
  REQUIRE(run("--trials 4 --extend-trials --eval 1 --config " + (b / "config.yaml").string() +
              " --resume " + (b / "checkpoints/checkpoint-0000000002.aegc").string() + " --out " +
              b.string()) == 0);
  CHECK(rowsWithoutTime(b / "monitor.csv") == rowsWithoutTime(a / "monitor.csv"));
  CHECK(lines(b / "trials.csv") == trials);  // cut back to the checkpoint, then continued
  const YAML::Node sb = YAML::LoadFile((b / "summary.json").string());
  CHECK(sb["actor_units"].as<int>() == s["actor_units"].as<int>());
  CHECK(sb["steps"].as<long>() == s["steps"].as<long>());

  // with the value scaling on, a resumed run repeats the uninterrupted one too
  const fs::path c = freshDir("c"), d = freshDir("d"), cfg = freshDir("cfg");
  fs::create_directories(cfg);
  std::ofstream(cfg / "scaled.yaml") << "noise:\n  v0: -6\n  v1: 0\n  min_scale: 0.1\n";
  const std::string scaled = " --config " + (cfg / "scaled.yaml").string();
  runWholeAndResumed("--seed 7" + scaled, "--eval 0", c, d);
  CHECK(rowsWithoutTime(d / "monitor.csv") == rowsWithoutTime(c / "monitor.csv"));
  CHECK(rowsWithoutTime(c / "monitor.csv") !=
        rowsWithoutTime(a / "monitor.csv"));  // the scaling acts
  // a checkpoint of the unscaled run does not load into a scaled agent
  CHECK(run("--trials 4 --eval 0" + scaled + " --resume " +
            (a / "checkpoints/checkpoint-0000000002.aegc").string() + " --out " + d.string()) != 0);
  fs::remove_all(c);
  fs::remove_all(d);
  fs::remove_all(cfg);

  CHECK(run("--trials 2 --out " + a.string()) == 2);  // holds a run
  CHECK(run("--replay " + (a / "checkpoints/checkpoint-0000000004.aegc").string() + " --out " +
            (a / "replay").string()) == 3);  // one greedy trial, not a success
  CHECK(fs::exists(a / "replay/replay.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE(
    "aegsbfn-standup: with drawn learning starts a resumed run repeats the uninterrupted one, "
    "and its trials start elsewhere than the fixed start's",
    "[standup][program]") {
  const fs::path preset =
      fs::path(__FILE__).parent_path() / "../../examples/standup/presets/drawn-starts.yaml";
  const fs::path a = freshDir("drawn-a"), b = freshDir("drawn-b"), fixed = freshDir("drawn-f");
  const std::string cfg = " --config " + preset.string();
  runWholeAndResumed("--seed 3" + cfg, "--eval 1", a, b);
  CHECK(rowsWithoutTime(b / "monitor.csv") == rowsWithoutTime(a / "monitor.csv"));
  CHECK(lines(b / "trials.csv") == lines(a / "trials.csv"));
  const YAML::Node sa = YAML::LoadFile((a / "summary.json").string());
  const YAML::Node sb = YAML::LoadFile((b / "summary.json").string());
  CHECK(sb["eval_mean_return"].as<double>() == sa["eval_mean_return"].as<double>());

  // the first trial's start is a drawn posture: its trajectory's first row differs
  REQUIRE(run("--trials 1 --seed 3 --eval 0 --out " + fixed.string()) == 0);
  const std::vector<std::string> drawn = lines(a / "trajectory-trial-00001.csv");
  const std::vector<std::string> nominal = lines(fixed / "trajectory-trial-00001.csv");
  REQUIRE(drawn.size() > 1);
  REQUIRE(nominal.size() > 1);
  CHECK(drawn[0] == nominal[0]);  // the same columns
  CHECK(drawn[1] != nominal[1]);
  for (const fs::path& p : {a, b, fixed}) fs::remove_all(p);
}

TEST_CASE("aegsbfn-runs: one folder per (seed, method), seed-major, a rerun skips them",
          "[standup][program]") {
  const fs::path out = freshDir("runs"), log = out.string() + ".stdout";
  const auto sweep = [&](const std::string& flags) {
    const std::string cmd = std::string(AEGSBFN_RUNS_EXE) + " --program aegsbfn-standup " + flags +
                            " --out " + out.string() + " -- --trials 2 --eval 0 >" + log.string() +
                            " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  REQUIRE(sweep("--seeds 0-1 --methods ae,a --jobs 1") == 0);
  std::vector<std::string> started;
  for (const std::string& l : lines(log))
    if (l.rfind("start ", 0) == 0) started.push_back(l.substr(6, l.find(" (log") - 6));
  const std::vector<std::string> expected{
      (out / "ae/seed-000").string(), (out / "a/seed-000").string(), (out / "ae/seed-001").string(),
      (out / "a/seed-001").string()};
  CHECK(started == expected);
  for (const char* method : {"ae", "a"})
    for (int seed : {0, 1}) {
      const fs::path dir = out / method / (seed == 0 ? "seed-000" : "seed-001");
      INFO(dir.string());
      REQUIRE(fs::exists(dir / "summary.json"));
      const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());  // JSON is YAML
      CHECK(summary["growth"].as<std::string>() == std::string(method));
      CHECK(summary["seed"].as<int>() == seed);
      CHECK(summary["trials"].as<int>() == 2);
    }
  // Run again: every folder is complete, so nothing starts.
  REQUIRE(sweep("--seeds 0-1 --methods ae,a --jobs 2") == 0);
  int skipped = 0;
  for (const std::string& l : lines(log)) {
    CHECK(l.rfind("start ", 0) != 0);
    skipped += l.rfind("skip ", 0) == 0;
  }
  CHECK(skipped == 4);
  CHECK(sweep("--seeds 0-1 --methods ae,bogus") == 2);
  CHECK(lines(log).at(0) == "aegsbfn-runs: --methods: expected ae, a or none, got 'bogus'");
  // A program that is not there is refused before any run starts.
  const int missing =
      std::system((std::string(AEGSBFN_RUNS_EXE) + " --program aegsbfn-nothing --out " +
                   out.string() + "-none >" + log.string() + " 2>&1")
                      .c_str());
  CHECK((WIFEXITED(missing) && WEXITSTATUS(missing) == 2));
  CHECK_THAT(lines(log).at(0), Catch::StartsWith("aegsbfn-runs: --program: no aegsbfn-nothing"));
  CHECK_FALSE(fs::exists(out.string() + "-none"));
  fs::remove_all(out);
  fs::remove(log);
}

// The learning outcome of the program's defaults, short: over 1000 trials
// AE-GSBFN learns to rise. In the 20-seed sweep of these defaults (g++ 12
// -O3, docs/reproducing.md "The defaults") the mean
// highest chest of trials 901-1000 exceeded that of trials 1-100 by 0.052 m
// on average over seeds 0-9 (0.002 to 0.088 per seed; 0.052 over seeds
// 0-3); another compiler's rounding gives other trajectories, so the test
// asks for 0.01 m over seeds 0-3, and for unit counts of the paper's order
// (72), far below the plain model's 600-900 at trial 1000. About 1.5
// minutes on 2 cores.
TEST_CASE("aegsbfn-standup: with its defaults AE-GSBFN learns to rise within 1000 trials",
          "[standup][program][learning]") {
  const fs::path out = freshDir("learn"), log = out.string() + ".stdout";
  const std::string cmd = std::string(AEGSBFN_RUNS_EXE) +
                          " --program aegsbfn-standup --seeds 0-3 --methods ae --jobs 2 --out " +
                          out.string() + " -- --trials 1000 --eval 0 >" + log.string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  double gain = 0.0;
  for (int seed = 0; seed < 4; ++seed) {
    const fs::path dir = out / "ae" / ("seed-00" + std::to_string(seed));
    REQUIRE(fs::exists(dir / "summary.json"));
    const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());
    // all 1000 trials, or fewer when the stop rule (run.stop_when_kept) ended
    // learning on a controller whose last 5 greedy episodes stood
    const int trials = summary["trials"].as<int>();
    if (summary["stopped_at_trial"].IsNull()) {
      CHECK(trials == 1000);
    } else {
      CHECK(summary["stopped_at_trial"].as<int>() == trials);
      CHECK(trials % 25 == 0);  // a greedy episode after every 25th trial decides
      CHECK(trials >= 125);     // the 5th of them stood, the noise off after the 1st
      CHECK(summary["success_rate_last_100"].as<double>() > 0.9);  // the noise was off
    }
    CHECK(summary["actor_units"].as<int>() < 200);
    double early = 0.0, late = 0.0;
    const std::vector<std::string> rows = lines(dir / "trials.csv");
    REQUIRE(rows.size() == std::size_t(trials) + 1);
    for (std::size_t k = 1; k < rows.size(); ++k) {
      std::stringstream ss(rows[k]);
      std::string cell;
      double chest = 0.0;
      for (int c = 0; std::getline(ss, cell, ','); ++c)
        if (c == 3) chest = std::stod(cell);  // max_chest_height
      if (k <= 100) early += chest / 100.0;
      if (k + 100 >= rows.size()) late += chest / 100.0;  // the last 100 trials
    }
    INFO("seed " << seed << ": mean highest chest " << early << " m (trials 1-100), " << late
                 << " m (901-1000), actor units " << summary["actor_units"].as<int>());
    gain += (late - early) / 4.0;
  }
  CHECK(gain > 0.01);
  fs::remove_all(out);
  fs::remove(log);
}

TEST_CASE("perturbedStart: every quantity drawn within its range, zero ranges keep the start",
          "[standup]") {
  const StandUpParams base = standUpExperimentParams();
  const Eigen::Vector3d lo(-2.1, 0.0, -1.0), hi(0.0, 2.094395, -0.04);
  StandUpPerturbationParams p;
  p.jointAngle = 0.03;
  p.seatHeight = 0.003;
  p.trunkPitch = 0.02;
  p.pushForce = 1.5;
  RandomStream rng(11);
  bool pushedBoth = false, pushedForward = false;
  for (int k = 0; k < 50; ++k) {
    const StandUpParams t = perturbedStart(base, p, rng, lo, hi);
    for (std::size_t j = 0; j < 3; ++j) {
      CHECK(std::abs(t.startAngles[j] - base.startAngles[j]) <= 0.03);
      CHECK(t.startAngles[j] != base.startAngles[j]);
    }
    CHECK(std::abs(t.seatHeight - 0.108) <= 0.003);  // the chair file's seat, perturbed
    CHECK(std::abs(t.startTrunkPitch - base.startTrunkPitch) <= 0.02);
    CHECK(std::abs(t.pushForce) <= 1.5);
    pushedForward = pushedForward || t.pushForce > 0.0;
    pushedBoth = pushedBoth || (pushedForward && t.pushForce < 0.0);
    CHECK(t.pushStart == p.pushStart);
    CHECK(t.pushSeconds == p.pushSeconds);
  }
  CHECK(pushedBoth);
  // a start on the edge of the range is clamped into it (with its target offset)
  const Eigen::Vector3d tight(-2.005, 0.0, -1.0);
  for (int k = 0; k < 20; ++k) {
    const StandUpParams t = perturbedStart(base, p, rng, tight, hi);
    CHECK(t.startAngles[0] >= -2.005);
    CHECK(t.startAngles[1] + base.startTargetOffset[1] <= hi[1]);
  }

  StandUpPerturbationParams none;
  none.jointAngle = none.seatHeight = none.trunkPitch = none.pushForce = 0.0;
  const StandUpParams same = perturbedStart(base, none, rng, lo, hi);
  CHECK(same.startAngles == base.startAngles);
  CHECK(same.seatHeight == 0.108);
  CHECK(same.startTrunkPitch == base.startTrunkPitch);
  CHECK(same.pushForce == 0.0);

  StandUpPerturbationParams bad;
  bad.jointAngle = -0.1;
  bad.pushSeconds = std::nan("");
  CHECK_THROWS_WITH(perturbedStart(base, bad, rng, lo, hi),
                    Catch::Contains("joint_angle must be finite and >= 0, got -0.1") &&
                        Catch::Contains("push_seconds must be finite and >= 0, got nan"));
}

TEST_CASE(
    "StandUpTask: a drawn learning start is the settled posture a task built there starts in, and "
    "evaluations and the defaults start from the one nominal posture",
    "[standup]") {
  const StandUpParams nominal = standUpExperimentParams();
  StandUpTask fixed(nominal);
  RandomStream r1(1), r2(2);
  const StandUpTask::State s0 = fixed.reset(r1);
  CHECK(fixed.reset(r2) == s0);  // without draws the stream is unused
  CHECK_FALSE(fixed.drawnStart());

  StandUpParams p = nominal;
  p.startDrawJointAngle = 0.03;
  p.startDrawSeatHeight = 0.003;
  p.startDrawTrunkPitch = 0.03;
  StandUpTask task(p);
  CHECK(task.state() == s0);  // built on the nominal start
  StandUpPerturbationParams ranges;
  ranges.jointAngle = 0.03;
  ranges.seatHeight = 0.003;
  ranges.trunkPitch = 0.03;
  ranges.pushForce = 0.0;
  for (std::uint64_t k = 0; k < 3; ++k) {
    RandomStream rng = RandomStream(7).split(k);
    RandomStream copy = rng;
    const StandUpTask::State s = task.reset(rng);
    CHECK(task.drawnStart());
    CHECK(task.observation().onSeat);
    CHECK(s != s0);
    // the oracle: a task whose own start is the drawn posture
    StandUpParams base = p;
    base.seatHeight = 0.108;  // chair.urdf's
    StandUpParams at = perturbedStart(base, ranges, copy, task.targetLower(), task.targetUpper());
    at.startDrawJointAngle = at.startDrawSeatHeight = at.startDrawTrunkPitch = 0.0;
    CHECK(StandUpTask(at).state() == s);
    double moved = 0.0;
    for (Index j : {0, 2, 4}) {
      CHECK(std::abs(s[j] - s0[j]) <= 0.03 + 0.02);  // the draw, and what settling adds
      moved = std::max(moved, std::abs(s[j] - s0[j]));
    }
    CHECK(moved > 1e-3);
    CHECK(task.step(StandUpTask::Action::Zero()).reward < 0.0);
  }

  CHECK_FALSE(task.setEvaluation(true));
  RandomStream any(9);
  CHECK(task.reset(any) == s0);
  CHECK_FALSE(task.drawnStart());
  CHECK(task.setEvaluation(false));
  CHECK(task.reset(any) != s0);

  StandUpParams bad = nominal;
  bad.startDrawSeatHeight = -0.001;
  bad.startDrawTrunkPitch = std::nan("");
  CHECK_THROWS_WITH(StandUpTask(bad),
                    Catch::Contains("start_draw_seat_height must be finite and >= 0, got -0.001") &&
                        Catch::Contains("start_draw_trunk_pitch must be finite and >= 0, got nan"));
}

TEST_CASE("StandUpTask: a push on the trunk while standing changes the trial, none leaves it",
          "[standup]") {
  // Standing still (the straight-stance test's targets); a 20 N forward push for
  // 0.2 s from t = 0.5 s must move the trunk, a zero push must not.
  StandUpParams still;
  still.startAngles = {0.0, 0.0, -0.04};
  still.startHipX = 0.05;
  still.trialSeconds = 1.5;
  still.balanceSeconds = 1.0;
  StandUpParams pushed = still;
  pushed.pushForce = 20.0;
  pushed.pushStart = 0.5;
  pushed.pushSeconds = 0.2;
  StandUpTask a(still), b(pushed);
  RandomStream rng(1);
  a.reset(rng);
  b.reset(rng);
  double largest = 0.0;
  for (int k = 0; k < 100; ++k) {
    const auto ta = a.step(StandUpTask::Action::Zero());
    const auto tb = b.step(StandUpTask::Action::Zero());
    if (k < 50) REQUIRE(ta.next == tb.next);  // identical until the push starts
    largest = std::max(largest, std::abs(ta.next[6] - tb.next[6]));
    if (ta.terminal || tb.terminal) break;
  }
  CHECK(largest > 0.01);  // rad of trunk pitch
}

TEST_CASE(
    "aegsbfn-standup: --eval-every writes evaluations.csv and a best checkpoint, "
    "and the learning rows stay the same",
    "[standup][program]") {
  const fs::path e = freshDir("eval-every"), f = freshDir("eval-none");
  REQUIRE(run("--trials 4 --seed 7 --eval 1 --eval-every 2 --eval-perturbed 2 --out " +
              e.string()) == 0);
  REQUIRE(run("--trials 4 --seed 7 --eval 1 --eval-perturbed 0 --out " + f.string()) == 0);
  CHECK(rowsWithoutTime(e / "monitor.csv") == rowsWithoutTime(f / "monitor.csv"));
  CHECK(lines(e / "trials.csv") == lines(f / "trials.csv"));
  const std::vector<std::string> ev = lines(e / "evaluations.csv");
  REQUIRE(ev.size() == 3);
  CHECK(ev[0] == kEvaluationsHeader);
  CHECK(ev[1].find(",2,") != std::string::npos);
  CHECK(ev[2].find(",4,") != std::string::npos);
  CHECK(ev[1].substr(ev[1].size() - 2) == ",1");  // the first evaluation is the best so far
  CHECK(fs::exists(e / "checkpoints/checkpoint-best.aegc"));
  CHECK_FALSE(fs::exists(f / "evaluations.csv"));
  const YAML::Node se = YAML::LoadFile((e / "summary.json").string());
  const YAML::Node sf = YAML::LoadFile((f / "summary.json").string());
  CHECK(se["evaluations"].as<int>() == 2);
  CHECK(se["best_eval_trial"].as<int>() >= 2);
  CHECK(se["eval_success_rate"].as<double>() == sf["eval_success_rate"].as<double>());
  CHECK(se["perturbed_eval_episodes"].as<int>() == 2);
  CHECK(se["perturbed_eval_successes"].as<int>() >= 0);
  CHECK(sf["perturbed_eval_episodes"].as<int>() == 0);
  CHECK(sf["evaluations"].as<int>() == 0);
  CHECK(sf["best_eval_trial"].IsNull());
  fs::remove_all(e);
  fs::remove_all(f);
}

/// A config's task section started standing still with a short trial: a
/// fresh actor's greedy episode stands, so the settling (and its stop rule)
/// has something to act on from the first trial.
const std::string kStandingStart =
    "task:\n  start_angles: [0.0, 0.0, -0.04]\n  start_hip_x: 0.05\n"
    "  start_target_offset: [0, 0, 0]\n  trial_seconds: 0.4\n  balance_seconds: 0.2\n";

TEST_CASE(
    "aegsbfn-standup: the greedy-gated success settling is on by default, logs each greedy "
    "episode in settle-greedy.csv, acts once they stand, and a resumed run repeats it",
    "[standup][program]") {
  const fs::path on = freshDir("settle-on"), off = freshDir("settle-off"),
                 resumed = freshDir("settle-resumed"), cfg = freshDir("settle-cfg"),
                 defaults = freshDir("settle-defaults");
  fs::create_directories(cfg);
  const std::string standing =
      kStandingStart + "noise:\n  settle_window: 2\n  settle_greedy_every: 1\n";
  std::ofstream(cfg / "on.yaml") << standing << "  settle_floor: 0.1\n";
  std::ofstream(cfg / "off.yaml") << standing << "  settle_floor: 1\nrun:\n  stop_when_kept: 0\n";
  const std::string args = "--trials 4 --seed 2 --eval 0 --checkpoint-every 2";
  REQUIRE(run(args + " --config " + (cfg / "on.yaml").string() + " --out " + on.string()) == 0);
  REQUIRE(run(args + " --config " + (cfg / "off.yaml").string() + " --out " + off.string()) == 0);
  CHECK(lines(on / "settle-greedy.csv") ==
        std::vector<std::string>{"1,1", "2,1", "3,1", "4,1"});  // trial, greedy episode stood
  CHECK_FALSE(fs::exists(off / "settle-greedy.csv"));
  const std::vector<std::string> a = rowsWithoutTime(on / "monitor.csv"),
                                 b = rowsWithoutTime(off / "monitor.csv");
  REQUIRE(a.size() == 4);
  REQUIRE(b.size() == 4);
  CHECK(a[0] == b[0]);  // the first trial runs before any greedy episode
  CHECK(a != b);        // then the noise is settled: other draws, other rows

  // resumed at trial 2: settle-greedy.csv cut back and read, the same rows after
  REQUIRE(run("--trials 2 --seed 2 --eval 0 --checkpoint-every 2 --config " +
              (cfg / "on.yaml").string() + " --out " + resumed.string()) == 0);
  std::ofstream(resumed / "settle-greedy.csv", std::ios::app) << "3,0\n";  // a killed run's line
  REQUIRE(run("--trials 4 --extend-trials --eval 0 --config " + (resumed / "config.yaml").string() +
              " --resume " + (resumed / "checkpoints/checkpoint-0000000002.aegc").string() +
              " --out " + resumed.string()) == 0);
  CHECK(rowsWithoutTime(resumed / "monitor.csv") == a);
  CHECK(lines(resumed / "settle-greedy.csv") == lines(on / "settle-greedy.csv"));

  // the program's defaults: a greedy episode after every 25th trial, the noise off
  // while the last one stood (window 1, floor 0)
  REQUIRE(run("--trials 1 --eval 0 --out " + defaults.string()) == 0);
  const YAML::Node c = YAML::LoadFile((defaults / "config.yaml").string());
  CHECK(c["noise"]["settle_floor"].as<double>() == 0.0);
  CHECK(c["noise"]["settle_window"].as<int>() == 1);
  CHECK(c["noise"]["settle_greedy_every"].as<int>() == 25);
  CHECK(c["run"]["stop_when_kept"].as<int>() == 5);  // learning ends once 5 in a row stood
  CHECK(c["agent"]["actor_weight_bound"].as<double>() == 3.0);
  for (const fs::path& d : {on, off, resumed, cfg, defaults}) fs::remove_all(d);
}

TEST_CASE(
    "aegsbfn-standup: run.stop_when_kept ends learning after that many greedy episodes in a row "
    "stood, with the last trial's outputs, and a resumed stopped run learns no more",
    "[standup][program]") {
  const fs::path out = freshDir("stop-kept"), cfg = freshDir("stop-cfg"),
                 log = freshDir("stop-log");
  fs::create_directories(cfg);
  fs::create_directories(log);
  const std::string standing =
      kStandingStart + "noise:\n  settle_window: 1\n  settle_floor: 0\n  settle_greedy_every: 2\n";
  std::ofstream(cfg / "stop.yaml") << standing << "run:\n  stop_when_kept: 2\n";
  std::ofstream(cfg / "off.yaml") << standing << "run:\n  stop_when_kept: 0\n";
  REQUIRE(run("--trials 10 --seed 2 --eval 1 --eval-perturbed 0 --config " +
              (cfg / "stop.yaml").string() + " --out " + out.string()) == 0);
  CHECK(lines(out / "settle-greedy.csv") == std::vector<std::string>{"2,1", "4,1"});
  const YAML::Node s = YAML::LoadFile((out / "summary.json").string());
  CHECK(s["trials"].as<int>() == 4);
  CHECK(s["stopped_at_trial"].as<int>() == 4);
  CHECK(s["eval_successes"].as<int>() == 1);
  CHECK(rowsWithoutTime(out / "monitor.csv").size() == 4);
  CHECK(lines(out / "trials.csv").size() == 5);
  CHECK(fs::exists(out / "trajectory-trial-00004.csv"));  // the last trial's, as at run.trials
  const fs::path last = out / "checkpoints/checkpoint-0000000004.aegc";
  REQUIRE(fs::exists(last));

  // resumed from the last checkpoint: the rule still holds, no trial is added
  const std::vector<std::string> rows = rowsWithoutTime(out / "monitor.csv");
  REQUIRE(runLogged("--eval 1 --config " + (out / "config.yaml").string() + " --resume " +
                        last.string() + " --out " + out.string(),
                    log / "resume.log") == 0);
  CHECK(rowsWithoutTime(out / "monitor.csv") == rows);
  CHECK(lines(out / "settle-greedy.csv") == std::vector<std::string>{"2,1", "4,1"});
  const YAML::Node r = YAML::LoadFile((out / "summary.json").string());
  CHECK(r["trials"].as<int>() == 4);
  CHECK(r["stopped_at_trial"].as<int>() == 4);

  // without the rule the same run learns its 10 trials; stopped_at_trial is null
  const fs::path full = freshDir("stop-off");
  REQUIRE(run("--trials 10 --seed 2 --eval 0 --config " + (cfg / "off.yaml").string() + " --out " +
              full.string()) == 0);
  CHECK(lines(full / "settle-greedy.csv").size() == 5);
  CHECK(rowsWithoutTime(full / "monitor.csv").size() == 10);
  CHECK(rowsWithoutTime(full / "monitor.csv")[3] == rows[3]);  // the same run up to the stop
  const YAML::Node f = YAML::LoadFile((full / "summary.json").string());
  CHECK(f["trials"].as<int>() == 10);
  CHECK(f["stopped_at_trial"].IsNull());

  // the rule without greedy episodes is refused before anything is written
  std::ofstream(cfg / "bad.yaml")
      << "noise:\n  settle_greedy_every: 0\nrun:\n  stop_when_kept: 3\n";
  const fs::path none = freshDir("stop-none");
  CHECK(runLogged("--trials 2 --config " + (cfg / "bad.yaml").string() + " --out " + none.string(),
                  log / "bad.log") == 2);
  CHECK_THAT(fileText(log / "bad.log"),
             Catch::Contains("run.stop_when_kept = 3 counts the greedy settling checks"));
  CHECK_FALSE(fs::exists(none));
  for (const fs::path& d : {out, cfg, log, full, none}) fs::remove_all(d);
}

TEST_CASE(
    "aegsbfn-standup: noise.settle_check_starts adds perturbed starts, drawn anew for each check, "
    "to every greedy check, a settle-greedy.csv line each, and a resumed run repeats them",
    "[standup][program]") {
  const fs::path out = freshDir("checks"), resumed = freshDir("checks-resumed"),
                 cfg = freshDir("checks-cfg"), log = freshDir("checks-log");
  fs::create_directories(cfg);
  fs::create_directories(log);
  std::ofstream(cfg / "checks.yaml")
      << kStandingStart
      << "  perturb_joint_angle: 0.2\n"  // wide enough that some checks' starts fall
         "noise:\n  settle_window: 1\n  settle_floor: 0\n  settle_greedy_every: 2\n"
         "  settle_check_starts: 3\nrun:\n  stop_when_kept: 0\n";
  const std::string config = " --config " + (cfg / "checks.yaml").string();
  REQUIRE(run("--trials 6 --seed 3 --eval 0 --checkpoint-every 2" + config + " --out " +
              out.string()) == 0);
  const std::vector<std::string> checks = lines(out / "settle-greedy.csv");
  REQUIRE(checks.size() == 12);  // after trials 2, 4 and 6: the learning start, then 3 drawn
  std::set<std::string> perturbed;
  for (std::size_t k = 0; k < checks.size(); ++k) {
    INFO("line " << k + 1 << ": " << checks[k]);
    CHECK(checks[k].substr(0, 2) == std::to_string(2 * (k / 4 + 1)) + ",");
    if (k % 4 == 0) CHECK(checks[k].back() == '1');  // the standing start stands
    if (k % 4 != 0) perturbed.insert(checks[k].substr(2));
  }
  CHECK(perturbed == std::set<std::string>{"0", "1"});  // some drawn starts stand, some fall

  REQUIRE(run("--trials 2 --seed 3 --eval 0 --checkpoint-every 2" + config + " --out " +
              resumed.string()) == 0);
  REQUIRE(run("--trials 6 --extend-trials --eval 0 --config " + (resumed / "config.yaml").string() +
              " --resume " + (resumed / "checkpoints/checkpoint-0000000002.aegc").string() +
              " --out " + resumed.string()) == 0);
  CHECK(lines(resumed / "settle-greedy.csv") == checks);
  CHECK(rowsWithoutTime(resumed / "monitor.csv") == rowsWithoutTime(out / "monitor.csv"));

  // the perturbed starts join greedy checks: without them the key is refused, named
  std::ofstream(cfg / "bad.yaml") << "noise:\n  settle_greedy_every: 0\n  settle_check_starts: "
                                     "2\nrun:\n  stop_when_kept: 0\n";
  const fs::path none = freshDir("checks-none");
  CHECK(runLogged("--trials 2 --config " + (cfg / "bad.yaml").string() + " --out " + none.string(),
                  log / "bad.log") == 2);
  CHECK_THAT(fileText(log / "bad.log"),
             Catch::Contains("noise.settle_check_starts = 2 joins the greedy settling checks"));
  CHECK_FALSE(fs::exists(none));
  for (const fs::path& d : {out, resumed, cfg, log, none}) fs::remove_all(d);
}

TEST_CASE(
    "aegsbfn-standup: task.model_file and task.chair_file choose the model files, which are "
    "checked before the run, resolved in config.yaml and hashed into the run identity",
    "[standup][program]") {
  const fs::path models = freshDir("models"), a = freshDir("model-default"),
                 b = freshDir("model-copy"), c = freshDir("model-relative"),
                 none = freshDir("model-none"), log = freshDir("model-log");
  fs::create_directories(models);
  const fs::path shipped = fs::path(AEGSBFN_MODEL_DIR) / "hoap1";
  fs::copy_file(shipped / "hoap1.urdf", models / "robot.urdf");
  fs::copy_file(shipped / "chair.urdf", models / "seat.urdf");
  auto config = [&](const std::string& name, const std::string& model, const std::string& chair) {
    std::ofstream(models / name) << "task:\n  model_file: " << model << "\n  chair_file: " << chair
                                 << "\n";
    return " --config " + (models / name).string();
  };
  const std::string copy =
      config("copy.yaml", (models / "robot.urdf").string(), (models / "seat.urdf").string());
  const std::string args = "--trials 3 --seed 5 --eval 0 --checkpoint-every 1";

  // A copy of the shipped files, given by key, is the same run: the same rows.
  REQUIRE(runLogged(args + " --out " + a.string(), log) == 0);
  REQUIRE(runLogged(args + copy + " --out " + b.string(), log) == 0);
  CHECK(rowsWithoutTime(b / "monitor.csv") == rowsWithoutTime(a / "monitor.csv"));
  CHECK(lines(b / "trials.csv") == lines(a / "trials.csv"));
  const YAML::Node ya = YAML::LoadFile((a / "config.yaml").string());
  const YAML::Node yb = YAML::LoadFile((b / "config.yaml").string());
  CHECK(ya["task"]["model_file"].as<std::string>() == (shipped / "hoap1.urdf").string());
  CHECK(ya["task"]["chair_file"].as<std::string>() == (shipped / "chair.urdf").string());
  CHECK(yb["task"]["model_file"].as<std::string>() == (models / "robot.urdf").string());
  CHECK(yb["task"]["chair_file"].as<std::string>() == (models / "seat.urdf").string());
  const std::string ida = fileText(a / "run-identity.txt"), idb = fileText(b / "run-identity.txt");
  CHECK_THAT(idb,
             Catch::Contains("model_file[0] = " + (models / "robot.urdf").string() + ", size "));
  CHECK_THAT(idb,
             Catch::Contains("model_file[1] = " + (models / "seat.urdf").string() + ", size "));
  auto hashOf = [](const std::string& id, const std::string& entry) {
    const auto at = id.find(entry + " = ");
    const auto size = id.find(", size ", at);
    return id.substr(size, id.find('\n', size) - size);
  };
  CHECK(hashOf(ida, "model_file[0]") == hashOf(idb, "model_file[0]"));  // the same content
  CHECK(hashOf(ida, "model_file[1]") == hashOf(idb, "model_file[1]"));
  CHECK(hashOf(ida, "model_file[0]") != hashOf(ida, "model_file[1]"));

  // A relative path is taken from the working directory and written resolved.
  REQUIRE(runLogged(
              args + config("relative.yaml", "robot.urdf", "./seat.urdf") + " --out " + c.string(),
              log, models) == 0);
  const YAML::Node yc = YAML::LoadFile((c / "config.yaml").string());
  CHECK(yc["task"]["model_file"].as<std::string>() == (models / "robot.urdf").string());
  CHECK(yc["task"]["chair_file"].as<std::string>() == (models / "seat.urdf").string());
  CHECK(rowsWithoutTime(c / "monitor.csv") == rowsWithoutTime(a / "monitor.csv"));

  // A file that cannot be read: exit 2 naming the key and the path, no --out.
  const std::string missing = (models / "missing.urdf").string();
  CHECK(runLogged(args + config("missing.yaml", missing, (models / "seat.urdf").string()) +
                      " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log), Catch::Contains("task.model_file = " + missing +
                                            ": cannot read the file: No such file or directory"));
  CHECK(run(args + " --config " + (models / "missing.yaml").string()) == 2);  // no --out
  CHECK(runLogged(args + config("folder.yaml", (models / "robot.urdf").string(), models.string()) +
                      " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log),
             Catch::Contains("task.chair_file = " + models.string() + ": a folder, not a file"));
  std::ofstream(models / "torn.urdf") << "<robot name=\"torn\"><link name=\"a\">";
  CHECK(runLogged(args +
                      config("torn.yaml", (models / "torn.urdf").string(),
                             (models / "seat.urdf").string()) +
                      " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log), Catch::Contains("task.model_file: " + (models / "torn.urdf").string()));
  CHECK_FALSE(fs::exists(none));

  // The same key, another content: --resume refuses, naming the file.
  const std::vector<std::string> before = lines(b / "monitor.csv");
  std::ofstream(models / "robot.urdf", std::ios::app) << "<!-- edited -->\n";
  CHECK(runLogged("--resume " + (b / "checkpoints/checkpoint-0000000002.aegc").string() +
                      " --trials 3 --eval 0 --out " + b.string(),
                  log) == 2);
  const std::string refusal = fileText(log);
  CHECK_THAT(refusal, Catch::Contains("--resume refused"));
  CHECK_THAT(refusal, Catch::Contains("model_file[0]: this invocation has " +
                                      (models / "robot.urdf").string() + ", size "));
  CHECK(refusal.find("model_file[1]") == std::string::npos);  // the chair is unchanged
  CHECK(lines(b / "monitor.csv") == before);
  for (const fs::path& p : {models, a, b, c, log}) fs::remove_all(p);
}
