// The stamping experiment (examples/stamping/): the gait template (the
// committed CSV is the generator's output; its timeline, lift and sway),
// the template reader's errors, the legs' IK over the template's range
// (round trips, soles parallel to the ground), StampingTask's state, reward
// and fall on scripted inputs (the scripted baseline stamps the full 17.9 s,
// the hold baseline falls to the right at the first lift), parameter
// validation, and the aegsbfn-stamping program's outputs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "preset_test_support.hpp"
#include "stamping/stamping_gait.hpp"
#include "stamping/stamping_task.hpp"
#include "tools/steps_log.hpp"

namespace fs = std::filesystem;
using namespace aegsbfn;
using namespace aegsbfn::examples;

namespace {

const std::string kGait = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/stamping_gait.csv";

fs::path freshDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("aegsbfn-test-stamping-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

int run(const std::string& args) {
  const std::string cmd = std::string(AEGSBFN_STAMPING_EXE) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs aegsbfn-stamping with stdout and stderr into `log`; returns the exit status.
int runLogged(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string(AEGSBFN_STAMPING_EXE) + " " + args + " >" + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string fileText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) out.push_back(c);
  return out;
}

/// The rows of a monitor.csv (its header included, the '#' line not)
/// without the wall-clock column t, for comparing two runs.
std::vector<std::string> monitorRowsWithoutTime(const fs::path& file) {
  std::vector<std::string> out;
  for (const std::string& l : lines(file)) {
    if (l.empty() || l[0] == '#') continue;
    auto c = cells(l);
    c.erase(c.begin() + 2);
    std::string kept;
    for (const auto& x : c) kept += x + ",";
    out.push_back(kept);
  }
  return out;
}

/// Runs 2 trials of `args` into `resumed` with a checkpoint at trial 2,
/// calls `between` if given (e.g. to leave a killed run's line), resumes
/// from the newest checkpoint up to `trials` and checks that monitor.csv
/// (without its wall-clock column) and trials.csv are those of the
/// uninterrupted run in `whole`.
void checkResumeRepeats(const std::string& args, int trials, const fs::path& whole,
                        const fs::path& resumed, const fs::path& log,
                        const std::function<void()>& between = {}) {
  REQUIRE(runLogged("--trials 2 --checkpoint-every 2" + args + " --out " + resumed.string(), log) ==
          0);
  if (between) between();
  REQUIRE(runLogged("--trials " + std::to_string(trials) +
                        " --extend-trials --eval 0 --resume latest --out " + resumed.string(),
                    log) == 0);
  CHECK(monitorRowsWithoutTime(resumed / "monitor.csv").size() == std::size_t(trials) + 1);
  CHECK(monitorRowsWithoutTime(resumed / "monitor.csv") ==
        monitorRowsWithoutTime(whole / "monitor.csv"));
  CHECK(lines(resumed / "trials.csv") == lines(whole / "trials.csv"));
}

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << text;
  return p;
}

/// Runs a whole trial with u(t) from `policy`.
template <class Policy>
void runTrial(StampingTask& t, Policy policy) {
  RandomStream rng(1);
  t.reset(rng);
  for (;;) {
    const auto tr = t.step(policy(t));
    if (tr.terminal || tr.truncated) return;
  }
}

}  // namespace

TEST_CASE("stamping gait: the committed CSV is the generator's output", "[stamping]") {
  std::ostringstream made;
  writeStampingGait(made, makeStampingGait());
  std::ifstream in(kGait);
  std::stringstream committed;
  committed << in.rdbuf();
  REQUIRE(committed.str() == made.str());
}

TEST_CASE("stamping gait: timeline, lift and sway of the template", "[stamping]") {
  const auto g = readStampingGait(kGait);
  REQUIRE(g.size() == 1790);
  CHECK(g.front().t == 0.0);
  CHECK(g.back().t == Approx(17.89));
  // Support switches at the decoded swing times, right foot first.
  int swings = 0;
  for (std::size_t k = 1; k < g.size(); ++k)
    if (g[k].support != g[k - 1].support && g[k].support != Support::Double) {
      ++swings;
      CHECK(g[k].support == (swings % 2 == 1 ? Support::Left : Support::Right));
      CHECK(g[k].t == Approx(StampingGaitData::swings[2 * std::size_t(swings - 1)]).margin(0.011));
    }
  CHECK(swings == 12);
  double firstPeak = 0.0, steadyPeak = 0.0, yMin = 1.0, yMax = -1.0;
  for (const auto& s : g) {
    if (s.support == Support::Double) CHECK(s.idleHeight == 0.0);
    (s.step == 1 ? firstPeak : steadyPeak) =
        std::max(s.step == 1 ? firstPeak : steadyPeak, s.idleHeight);
    CHECK(s.waistY == Approx(-0.1816 * std::sin(s.hipRoll)).margin(1e-6));
    yMin = std::min(yMin, s.waistY);
    yMax = std::max(yMax, s.waistY);
    // Over the support foot at mid-swing: left support -> waist left.
    if (s.support != Support::Double && s.idleHeight > 0.019)
      CHECK((s.support == Support::Left ? s.waistY : -s.waistY) > 0.03);
  }
  CHECK(firstPeak == Approx(0.015).margin(3e-4));
  CHECK(steadyPeak == Approx(0.020).margin(3e-4));
  CHECK(yMin == Approx(-0.049).margin(0.002));
  CHECK(yMax == Approx(0.043).margin(0.002));
  CHECK(g.front().waistY == 0.0);
  CHECK(std::abs(g.back().waistY) < 1e-6);
}

TEST_CASE("stamping gait: bad template files fail with the line and the reason", "[stamping]") {
  const std::string head = std::string(kGaitHeader) + "\n";
  const auto message = [](const fs::path& p) {  // the file is removed after it is read
    std::string what = "no error";
    try {
      (void)readStampingGait(p.string());
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    std::error_code ignored;
    fs::remove(p, ignored);
    return what;
  };
  CHECK_THAT(message("/nonexistent/gait.csv"), Catch::Contains("cannot open"));
  CHECK_THAT(message(writeFile("gait-header", "t,support\n0,double,0,0,0,0\n")),
             Catch::Contains(":1: expected the header"));
  CHECK_THAT(message(writeFile("gait-support", head + "0.00,both,0,0,0,0\n")),
             Catch::Contains(":2: support must be double, left or right, got 'both'"));
  CHECK_THAT(message(writeFile("gait-gap", head + "0.00,double,0,0,0,0\n0.02,double,0,0,0,0\n")),
             Catch::Contains(":3: expected t = 0.01"));
  CHECK_THAT(message(writeFile("gait-lift", head + "0.00,double,0.01,0,0,0\n")),
             Catch::Contains("idle_height must be 0 in double support"));
  CHECK_THAT(message(writeFile("gait-number", head + "0.00,left,x,0,0,0\n")),
             Catch::Contains("expected 6 numeric fields"));
  CHECK_THAT(message(writeFile("gait-empty", head)), Catch::Contains("no rows"));
}

TEST_CASE("stamping gait: the phase advances by pi from one swing start to the next",
          "[stamping]") {
  const auto g = readStampingGait(kGait);
  const std::vector<double> phase = gaitPhases(g);
  REQUIRE(phase.size() == g.size());
  // Oracle: the swing starts of the decoded timeline, right foot first.
  const double pi = std::numbers::pi;
  const auto& sw = StampingGaitData::swings;
  const double half = (sw[22] - sw[2]) / 10.0;  // mean of steps 2-11 (start to next start)
  for (std::size_t k = 0; k < 12; ++k) {
    const auto row = std::size_t(std::llround(sw[2 * k] / 0.01));
    INFO("swing " << k + 1 << " at row " << row);
    CHECK(phase[row] == Approx(pi * double(k)).margin(1e-9));
  }
  // Before the first swing the phase runs at the steady half cycle; rows
  // between two starts share the step's rate; it never goes back.
  CHECK(phase[0] == Approx(-pi * sw[0] / half));
  const std::size_t mid = std::size_t(std::llround((sw[8] + sw[10]) / 2.0 / 0.01));
  CHECK(phase[mid] == Approx(4.5 * pi).margin(pi * 0.01 / (sw[10] - sw[8])));
  for (std::size_t k = 1; k < phase.size(); ++k) REQUIRE(phase[k] > phase[k - 1]);
  CHECK(phase.back() == Approx(11.0 * pi + pi * (g.back().t - sw[22]) / half));

  std::vector<GaitSample> two(g.begin(), g.begin() + std::ptrdiff_t(sw[4] / 0.01));  // 2 swings
  CHECK_THROWS_WITH(gaitPhases(two), Catch::Contains("the template has 2 swings"));
}

TEST_CASE("stamping IK: round trips over the template's range, soles parallel to the ground",
          "[stamping]") {
  const auto g = readStampingGait(kGait);
  for (const LegSide side : {LegSide::Right, LegSide::Left}) {
    StampingLegIk ik(side, 0.01, 0.003, 3e-4);
    const auto full = hoap1LegChain<double>(side, LegDirection::PelvisToFoot);
    auto ws = full.makeWorkspace();
    const double y = side == LegSide::Left ? 0.039 : -0.039;
    IkCounts counts;
    for (std::size_t k = 0; k < g.size(); k += 7) {
      const double lift =
          (side == LegSide::Right) == (g[k].support == Support::Left) ? g[k].idleHeight : 0.0;
      for (const double dp : {0.0, 0.003, -0.003}) {  // inside the 18 deg ankle roll
        const double p = g[k].waistY + dp;
        const Eigen::Vector3d ankle(-0.01, y - p, lift + 0.040 - 0.2216);
        const Eigen::Matrix<double, 6, 1> q = ik.solve(ankle, counts);
        const Eigen::Isometry3d sole = full.forwardKinematics(q, ws);
        CHECK((sole.translation() - (ankle - Eigen::Vector3d(0, 0, 0.040))).norm() < 2e-5);
        CHECK((sole.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-9);
        CHECK(q[0] == 0.0);
      }
    }
    CHECK(counts.solves > 700);
    CHECK(counts.notConverged == 0);
    CHECK(counts.singular == 0);
    CHECK(counts.jointLimit == 0);
    CHECK(counts.damped == counts.solves);  // w < w0 = 0.003 m^3 everywhere (docs/stamping.md)
  }
}

TEST_CASE("stamping IK: targets out of reach or past the limits are counted, never hidden",
          "[stamping]") {
  StampingLegIk ik(LegSide::Right, 0.01, 0.003, 3e-4);
  IkCounts c;
  (void)ik.solve(Eigen::Vector3d(0, -0.039, -0.30), c);  // 0.30 m: beyond the 0.197 m leg
  CHECK(c.notConverged == 1);
  IkCounts straight;
  (void)ik.solve(Eigen::Vector3d(0, -0.039, -0.1969), straight);  // knee all but straight
  CHECK(ik.manipulability() < 1.26e-3);                           // below the crouch's
  CHECK(straight.singular == (ik.manipulability() < 3e-4 ? 1u : 0u));
  IkCounts wide;
  (void)ik.solve(Eigen::Vector3d(0, -0.039 - 0.09, -0.17), wide);  // ankle roll past 18 deg
  CHECK(wide.jointLimit == 1);
  CHECK(wide.failures() >= 1);
}

TEST_CASE("StampingTask: parameters are validated with one message naming each key", "[stamping]") {
  StampingParams p;
  p.uMax = 0.0;
  p.waistHeight = 0.3;
  p.maxRoll = -1.0;
  try {
    StampingTask t(p);
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("u_max"));
    CHECK_THAT(m, Catch::Contains("waist_height must be in (0.1, 0.237) m"));
    CHECK_THAT(m, Catch::Contains("max_roll"));
  }
  StampingParams q;
  q.gaitFile = "/nonexistent/gait.csv";
  CHECK_THROWS_WITH(StampingTask(q), Catch::Contains("cannot open '/nonexistent/gait.csv'"));
}

TEST_CASE("StampingTask: start state, action clip and the reward of eq. 22", "[stamping]") {
  StampingTask t;
  RandomStream rng(1);
  const auto s = t.reset(rng);
  // Crouch, p = 0: hip rolls 0, the same hip pitch and knee on both legs.
  CHECK(std::abs(s[0]) < 0.01);
  CHECK(std::abs(s[2]) < 0.01);
  CHECK(s[10] == Approx(s[12]).margin(0.01));
  CHECK(s[14] == Approx(s[16]).margin(0.01));
  CHECK(s[14] > 0.7);  // knee about 45 deg
  CHECK(s[10] == Approx(t.angle(0, 2)));
  CHECK(s[18] == Approx(t.imu().pitch));
  CHECK(s[8] == Approx(t.imu().roll));
  // u beyond u_max is clipped and counted; the reward is -20 |p - p(0)|.
  auto tr = t.step(StampingTask::Action(0.01));
  CHECK(t.p() == Approx(0.0025));
  CHECK(t.trialStats().actionClips == 1);
  CHECK(tr.reward == Approx(-20.0 * 0.0025));
  tr = t.step(StampingTask::Action(-0.001));
  CHECK(t.p() == Approx(0.0015));
  CHECK(tr.reward == Approx(-20.0 * 0.0015));
  CHECK_FALSE(tr.terminal);
  // p moved left: the hips roll the feet to the right of the waist.
  for (int k = 0; k < 30; ++k) tr = t.step(StampingTask::Action(0.001));
  CHECK(t.state()[0] < -0.05);
  CHECK(t.state()[2] < -0.05);  // left hip roll too
  CHECK(t.state()[4] > 0.05);   // right ankle roll = -hip roll
}

TEST_CASE(
    "PhaseStampingTask: the state is eq. 20's with the gait phase's sin and cos, and the "
    "task type must match task.observe_phase",
    "[stamping]") {
  StampingParams withPhase;
  withPhase.observePhase = true;
  StampingTask paper;
  PhaseStampingTask phased(withPhase);
  const std::vector<double> phase = gaitPhases(phased.gait());
  RandomStream rng(1);
  const auto check = [&](const StampingTask::State& s, const PhaseStampingTask::State& x) {
    INFO("step " << phased.steps());
    REQUIRE(x.head<20>() == s);  // the same plant, the same 20 values, bit for bit
    CHECK(x[20] == std::sin(phase[std::size_t(phased.steps())]));
    CHECK(x[21] == std::cos(phase[std::size_t(phased.steps())]));
  };
  check(paper.reset(rng), phased.reset(rng));
  // The scripted sway through the first lift (row 135) and a step.
  for (int k = 0; k < 300; ++k) {
    const auto a = paper.step(paper.idealAction());
    const auto b = phased.step(phased.idealAction());
    REQUIRE(a.reward == b.reward);
    check(a.next, b.next);
  }
  CHECK(phased.state()[20] == Approx(std::sin(phase[300])));

  CHECK_THROWS_WITH(PhaseStampingTask(StampingParams{}),
                    Catch::Contains("observe_phase is false but this task's state is 22-D"));
  CHECK_THROWS_WITH(StampingTask(withPhase),
                    Catch::Contains("observe_phase is true but this task's state is 20-D"));
}

TEST_CASE(
    "WaistZStampingTask: with u_z = 0 it is StampingTask bit for bit, u_z lowers the waist within "
    "its range (clips and clamps counted), and the task type must match task.waist_z_action",
    "[stamping]") {
  using Action = WaistZStampingTask::Action;
  StampingParams withZ;
  withZ.waistZAction = true;
  StampingTask paper;
  WaistZStampingTask task(withZ);
  RandomStream rng(1);
  REQUIRE(task.reset(rng) == paper.reset(rng));
  for (int k = 0; k < 300; ++k) {  // the scripted sway through the first lift (row 135)
    const Action u = task.idealAction();
    REQUIRE(u[1] == 0.0);
    const auto a = paper.step(paper.idealAction());
    const auto b = task.step(u);
    REQUIRE(a.reward == b.reward);
    REQUIRE(a.next == b.next);
  }

  // Down at u_max per step, within the double support before the first lift.
  task.setRecording(true);
  task.reset(rng);
  const double h0 = task.plant().basePose()[2], uMax = withZ.uMax;
  for (int k = 1; k <= 4; ++k) {
    task.step(Action(0.0, -uMax));
    CHECK(task.waistZ() == Approx(-k * uMax));
  }
  task.step(Action(0.0, -10.0 * uMax));  // clipped to u_max
  CHECK(task.waistZ() == Approx(-5.0 * uMax));
  CHECK(task.trialStats().actionClips == 1);
  for (int k = 0; k < 5; ++k) task.step(Action(0.0, -uMax));  // 10 steps down: past the 8 to -20 mm
  CHECK(task.waistZ() == withZ.waistZMin);
  CHECK(task.trialStats().zClamps >= 1);
  for (int k = 0; k < 90; ++k) REQUIRE_FALSE(task.step(Action(0.0, 0.0)).terminal);
  // The IK puts the pelvis 20 mm lower and the servos follow it.
  CHECK(task.plant().basePose()[2] == Approx(h0 + withZ.waistZMin).margin(2e-3));
  CHECK(task.trialStats().zMin == withZ.waistZMin);
  CHECK(task.trialStats().zMax == 0.0);
  CHECK(task.trialStats().ik.failures() == 0);
  REQUIRE(task.stepLog().size() == 100);
  CHECK(task.stepLog().back().waistZ == withZ.waistZMin);
  task.reset(rng);  // up from the crouch is clamped at waist_z_max 0
  const std::uint64_t before = task.trialStats().zClamps;
  task.step(Action(0.0, uMax));
  CHECK(task.waistZ() == 0.0);
  CHECK(task.trialStats().zClamps == before + 1);

  CHECK_THROWS_WITH(WaistZStampingTask(StampingParams{}),
                    Catch::Contains("waist_z_action is false but this task's action is 2-D"));
  CHECK_THROWS_WITH(StampingTask(withZ),
                    Catch::Contains("waist_z_action is true but this task's action is 1-D"));
  StampingParams bad = withZ;
  bad.waistZMin = 0.01;
  CHECK_THROWS_WITH(bad.validate(), Catch::Contains("waist_z_min must be <= 0 <= waist_z_max"));
}

TEST_CASE("StampingTask: a non-finite action ends the trial before it reaches the plant",
          "[stamping]") {
  StampingTask t;
  RandomStream rng(1);
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    INFO(bad);
    t.reset(rng);
    for (int k = 0; k < 3; ++k) REQUIRE_FALSE(t.step(StampingTask::Action(0.001)).terminal);
    const double p = t.p(), time = t.plant().time();
    const StampingTask::State state = t.state();
    const auto stats = t.trialStats();
    const auto tr = t.step(StampingTask::Action(bad));
    CHECK(tr.terminal);
    CHECK(tr.reward == t.params().fallReward);
    CHECK(tr.next == state);
    CHECK(t.outcome() == StampingOutcome::NonFiniteAction);
    CHECK(std::string(toString(t.outcome())) == "non_finite_action");
    CHECK(t.direction() == FallDirection::None);
    CHECK_FALSE(t.success());
    CHECK(t.steps() == 4);
    CHECK(t.p() == p);
    CHECK(t.plant().time() == time);  // the plant was not stepped
    CHECK(t.trialStats().actionClips == stats.actionClips);
    CHECK(t.trialStats().pClamps == stats.pClamps);
    CHECK(t.trialStats().ik.solves == stats.ik.solves);  // no IK solved for it
  }
}

TEST_CASE("StampingTask: the scripted baseline stamps the full 17.9 s", "[stamping]") {
  StampingTask t;
  t.setRecording(true);
  runTrial(t, [](const StampingTask& task) { return task.idealAction(); });
  CHECK(t.outcome() == StampingOutcome::Stamped);
  CHECK(t.success());
  CHECK(t.steps() == 1790);
  CHECK(t.direction() == FallDirection::None);
  const auto& st = t.trialStats();
  CHECK(st.pMin == Approx(-0.049).margin(0.002));
  CHECK(st.pMax == Approx(0.043).margin(0.002));
  CHECK(st.ik.failures() == 0);
  // The idle foot clears the floor by at least 15 mm in every left step
  // after the first (10.7 mm), and rises in every right step.
  CHECK(st.clearance[1] > 0.01);
  for (std::size_t k = 3; k < 12; k += 2) CHECK(st.clearance[k] > 0.015);
  // (the first right step lifts it 0.7 mm, too little to test on)
  for (std::size_t k = 2; k < 12; k += 2) CHECK(st.clearance[k] > 0.001);
  // The step log follows the template.
  REQUIRE(t.stepLog().size() == 1790);
  double worst = 0.0;
  for (const auto& r : t.stepLog()) worst = std::max(worst, std::abs(r.p - r.pIdeal));
  CHECK(worst < 1e-9);
}

TEST_CASE("StampingTask: the hold baseline falls to the right at the first lift", "[stamping]") {
  StampingTask t;
  runTrial(t, [](const StampingTask&) { return StampingTask::Action(0.0); });
  CHECK(t.outcome() == StampingOutcome::Fell);
  CHECK(t.direction() == FallDirection::Right);
  const double fall = double(t.steps()) * 0.01;
  CHECK(fall > 1.35);  // the right foot lifts at 1.35 s
  CHECK(fall < 3.0);
  CHECK(t.imu().roll > 0.0);  // leaning right
  // The fall step's reward is the fall reward, and the trial is over.
  RandomStream rng(1);
  t.reset(rng);
  Transition<StampingTask::State> tr;
  do tr = t.step(StampingTask::Action(0.0));
  while (!tr.terminal && !tr.truncated);
  CHECK(tr.terminal);
  CHECK(tr.reward == -20.0);
}

// What the reward asks for (docs/stamping.md): the returns of the two
// baselines, from the start, over the step log.
double discountedReturn(const StampingTask& t, double gamma) {
  double g = 0.0, w = 1.0;
  for (const auto& r : t.stepLog()) {
    g += w * r.reward;
    w *= gamma;
  }
  return g;
}

/// The scripted and the hold baseline of p, each run for one trial with
/// its steps recorded: the scripted one stamps, the hold one falls
/// (required).
struct Baselines {
  explicit Baselines(const StampingParams& p) : scripted(p), hold(p) {
    scripted.setRecording(true);
    hold.setRecording(true);
    runTrial(scripted, [](const StampingTask& task) { return task.idealAction(); });
    runTrial(hold, [](const StampingTask&) { return StampingTask::Action(0.0); });
    REQUIRE(scripted.success());
    REQUIRE_FALSE(hold.success());
  }
  StampingTask scripted, hold;
};

TEST_CASE(
    "StampingTask: the eq. 22 reading values the hold baseline's fall above the template's "
    "stamping, and the fall-only reward values the stamping above the fall",
    "[stamping]") {
  for (const double weight : {20.0, 0.0}) {
    StampingParams p;
    p.rewardWeight = weight;
    Baselines b(p);
    auto& [scripted, hold] = b;
    for (const double gamma : {0.9, 0.99, 1.0}) {
      INFO("reward_weight " << weight << ", gamma " << gamma << ": scripted "
                            << discountedReturn(scripted, gamma) << ", hold "
                            << discountedReturn(hold, gamma));
      if (weight > 0.0)  // the sway the robot needs costs more than the fall it avoids
        CHECK(discountedReturn(hold, gamma) > discountedReturn(scripted, gamma));
      else
        CHECK(discountedReturn(scripted, gamma) > discountedReturn(hold, gamma));
    }
  }
}

TEST_CASE(
    "StampingTask: the template-tracking reward costs the scripted stamping next to nothing and "
    "the hold baseline's fall more, and a reward_reference it does not know is refused",
    "[stamping]") {
  StampingParams p;
  p.rewardReference = "template";
  Baselines b(p);
  auto& [scripted, hold] = b;
  const double s = discountedReturn(scripted, 1.0), h = discountedReturn(hold, 1.0);
  INFO("scripted " << s << ", hold " << h);
  CHECK(s > -1e-6);  // p follows p_ideal to rounding
  CHECK(s <= 0.0);
  CHECK(h < -100.0);  // 2.07 s with the waist 0-49 mm from p_ideal, then the fall
  for (const double gamma : {0.9, 0.99})
    CHECK(discountedReturn(scripted, gamma) > discountedReturn(hold, gamma));

  StampingParams bad;
  bad.rewardReference = "support";
  CHECK_THROWS_WITH(StampingTask(bad),
                    Catch::Contains("reward_reference must be start or template, got 'support'"));
}

TEST_CASE("StampingTask: a waist pushed far left falls to the left", "[stamping]") {
  StampingParams p;
  p.pMax = 0.06;
  StampingTask t(p);
  runTrial(t, [](const StampingTask&) { return StampingTask::Action(0.0025); });
  CHECK(t.outcome() == StampingOutcome::Fell);
  CHECK(t.direction() == FallDirection::Left);
  CHECK(t.trialStats().pMax == Approx(0.06));
  CHECK(t.trialStats().ik.jointLimit > 0);  // ankle roll at its 18 deg limit
}

TEST_CASE("aegsbfn-stamping: the shipped presets load and run, with their keys in config.yaml",
          "[stamping]") {
  const fs::path presets = fs::path(__FILE__).parent_path() / "../../examples/stamping/presets";
  REQUIRE(fs::is_directory(presets));
  int n = 0;
  for (const auto& entry : fs::directory_iterator(presets)) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    INFO(entry.path().string());
    const fs::path out = freshDir("preset-" + entry.path().stem().string());
    CHECK(run("--trials 2 --eval 0 --config " + entry.path().string() + " --out " + out.string()) ==
          0);
    aegsbfn::test::checkPresetResolved(entry.path(), out / "config.yaml");
    fs::remove_all(out);
  }
  CHECK(n >= 2);
}

namespace {

/// The largest |p(t+1) - p(t)| of a steps-trial-*.csv, m.
double largestWaistStep(const fs::path& steps) {
  const aegsbfn::tools::StepsLog log(steps.string());
  const std::vector<double>& p = log.p();
  double largest = 0.0;
  for (std::size_t k = 1; k < p.size(); ++k) largest = std::max(largest, std::abs(p[k] - p[k - 1]));
  return largest;
}

}  // namespace

TEST_CASE(
    "aegsbfn-stamping: agent.actor_weight_bound reaches the actor: the greedy waist step stays "
    "within u_max g(B)",
    "[stamping]") {
  // Seed 3 with the tracking reward: 12 learning trials, then a greedy replay
  // of the last checkpoint (no noise: the waist step is u_max g(sum w b)).
  // With B = 0.5 every step is within u_max g(0.5) = 2.5 mm * tanh(0.25);
  // the same run without the bound steps further, so the bound is what holds.
  const double limit = 0.0025 * std::tanh(0.25);
  double largest[2];
  for (int bounded = 0; bounded < 2; ++bounded) {
    const fs::path out = freshDir("bound-" + std::to_string(bounded));
    const fs::path cfg =
        writeFile("bound", std::string("task:\n  reward_reference: template\n") +
                               (bounded ? "agent:\n  actor_weight_bound: 0.5\n" : ""));
    REQUIRE(run("--seed 3 --trials 12 --eval 0 --config " + cfg.string() + " --out " +
                out.string()) == 0);
    const int replay = run("--replay " + (out / "checkpoints/checkpoint-0000000012.aegc").string() +
                           " --config " + cfg.string() + " --out " + (out / "replay").string());
    CHECK((replay == 0 || replay == 3));  // 3: the replayed episode fell
    largest[bounded] = largestWaistStep(out / "replay/steps-trial-00001.csv");
    fs::remove_all(out);
    fs::remove(cfg);
  }
  INFO("largest greedy waist step, m: without the bound " << largest[0] << ", with B = 0.5 "
                                                          << largest[1]);
  CHECK(largest[1] <= limit + 2e-6);  // p is written to the micrometre
  CHECK(largest[0] > limit);
}

TEST_CASE(
    "aegsbfn-stamping: task.observe_phase runs the 22-D build, its resumed run repeats the "
    "uninterrupted one, and a 20-entry shape is refused",
    "[stamping]") {
  const std::string preset =
      (fs::path(__FILE__).parent_path() / "../../examples/stamping/presets/tracking-phase.yaml")
          .string();
  const fs::path whole = freshDir("phase-whole"), resumed = freshDir("phase-resumed"),
                 log = freshDir("phase-log");
  const std::string common = " --seed 3 --eval 0 --config " + preset;
  REQUIRE(runLogged("--trials 4" + common + " --out " + whole.string(), log) == 0);
  const YAML::Node config = YAML::LoadFile((whole / "config.yaml").string());
  CHECK(config["task"]["observe_phase"].as<bool>());
  const auto shape = config["agent"]["actor_shape"].as<std::vector<double>>();
  REQUIRE(shape.size() == 22);
  CHECK(shape[20] == 4.0);
  CHECK(shape[21] == 4.0);
  CHECK(config["agent"]["critic_shape"].as<std::vector<double>>() == shape);

  // Resumed from its own folder (config.yaml read from there): the variant
  // is chosen again and the rows are the uninterrupted run's.
  checkResumeRepeats(common, 4, whole, resumed, log);
  // The 20-D program refuses the 22-D agent's checkpoint; with its config it replays.
  const std::string ckpt = (resumed / "checkpoints/checkpoint-0000000004.aegc").string();
  CHECK(runLogged("--replay " + ckpt + " --out " + (whole / "replay-20").string(), log) == 1);
  const int replay = runLogged(
      "--replay " + ckpt + " --config " + preset + " --out " + (whole / "replay").string(), log);
  CHECK((replay == 0 || replay == 3));
  CHECK(fs::exists(whole / "replay/steps-trial-00001.csv"));

  std::ofstream(log.string() + ".yaml")
      << "task:\n  observe_phase: true\nagent:\n  actor_shape: [2, 1.1, 2, 1.1, 2, 1.1, 2, "
         "1.1, 2, 1.1, 2, 1.1, 2, 1.1, 2, 1.1, 2, 1.1, 2, 1.1]\n";
  const fs::path none = freshDir("phase-none");
  CHECK(runLogged("--trials 1 --config " + log.string() + ".yaml --out " + none.string(), log) ==
        2);
  CHECK_THAT(fileText(log), Catch::Contains("agent.actor_shape"));
  CHECK_FALSE(fs::exists(none));
  for (const fs::path& p : {whole, resumed, log, fs::path(log.string() + ".yaml")})
    fs::remove_all(p);
}

TEST_CASE(
    "aegsbfn-stamping: task.waist_z_action runs the 2-D action build, its resumed run repeats "
    "the uninterrupted one, and the waist-z action with the phase is refused",
    "[stamping]") {
  const fs::path cfg = freshDir("z-cfg"), whole = freshDir("z-whole"),
                 resumed = freshDir("z-resumed"), log = freshDir("z-log");
  fs::create_directories(cfg);
  std::ofstream(cfg / "z.yaml") << "task:\n  reward_reference: template\n  waist_z_action: true\n";
  const std::string common = " --seed 3 --eval 0 --config " + (cfg / "z.yaml").string();
  REQUIRE(runLogged("--trials 3" + common + " --out " + whole.string(), log) == 0);
  CHECK(YAML::LoadFile((whole / "config.yaml").string())["task"]["waist_z_action"].as<bool>());
  // The waist moved: trials.csv's z range and the step log's waist_z column.
  const auto header = cells(lines(whole / "trials.csv")[0]);
  const auto first = cells(lines(whole / "trials.csv")[1]);
  REQUIRE(header.size() == first.size());
  REQUIRE(header[header.size() - 3] == "z_min");
  CHECK(std::stod(first[first.size() - 3]) < 0.0);
  CHECK(cells(lines(whole / "steps-trial-00001.csv")[0]).back() == "waist_z");

  checkResumeRepeats(common, 3, whole, resumed, log);

  std::ofstream(cfg / "both.yaml") << "task:\n  waist_z_action: true\n  observe_phase: true\n";
  const fs::path none = freshDir("z-none");
  CHECK(runLogged("--trials 1 --config " + (cfg / "both.yaml").string() + " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log), Catch::Contains("task.observe_phase and task.waist_z_action"));
  CHECK_FALSE(fs::exists(none));
  for (const fs::path& p : {cfg, whole, resumed, log}) fs::remove_all(p);
}

TEST_CASE(
    "aegsbfn-stamping: the greedy-gated success settling is off by default, logs each greedy "
    "episode in settle-greedy.csv, acts once they stamp, and a resumed run repeats it",
    "[stamping][settling]") {
  const fs::path cfg = freshDir("settle-cfg"), on = freshDir("settle-on"),
                 off = freshDir("settle-off"), resumed = freshDir("settle-resumed"),
                 log = freshDir("settle-log");
  // The template's first 0.4 s (double support, before the first lift): a
  // fresh actor's greedy episode stamps it, so the settling acts from trial 1.
  fs::create_directories(cfg);
  {
    std::ifstream in(kGait);
    std::ofstream gait(cfg / "short.csv");
    std::string line;
    for (int k = 0; k < 41 && std::getline(in, line); ++k) gait << line << '\n';
  }
  const std::string task = "task:\n  gait_file: " + (cfg / "short.csv").string() + "\n";
  std::ofstream(cfg / "off.yaml") << task;
  std::ofstream(cfg / "on.yaml")
      << task << "noise:\n  settle_floor: 0.1\n  settle_window: 2\n  settle_greedy_every: 1\n";
  const std::string args = "--trials 4 --seed 2 --eval 0 --checkpoint-every 2 --config ";
  REQUIRE(runLogged(args + (cfg / "on.yaml").string() + " --out " + on.string(), log) == 0);
  REQUIRE(runLogged(args + (cfg / "off.yaml").string() + " --out " + off.string(), log) == 0);
  CHECK(lines(on / "settle-greedy.csv") ==
        std::vector<std::string>{"1,1", "2,1", "3,1", "4,1"});  // trial, greedy episode stamped
  CHECK_FALSE(fs::exists(off / "settle-greedy.csv"));
  const auto a = monitorRowsWithoutTime(on / "monitor.csv"),
             b = monitorRowsWithoutTime(off / "monitor.csv");
  REQUIRE(a.size() == 5);  // the header and 4 trials
  REQUIRE(b.size() == 5);
  CHECK(a[1] == b[1]);  // the first trial runs before any greedy episode
  CHECK(a != b);        // then the noise is settled: other draws, other rows
  CHECK(YAML::LoadFile((on / "summary.json").string())["noise_trial_scale"].as<double>() ==
        Approx(0.1));  // both of the last 2 greedy episodes stamped
  const YAML::Node defaults = YAML::LoadFile((off / "config.yaml").string());
  CHECK(defaults["noise"]["settle_floor"].as<double>() == 1.0);
  CHECK(YAML::LoadFile((off / "summary.json").string())["noise_trial_scale"].as<double>() == 1.0);

  // resumed at trial 2 after a killed run's line: settle-greedy.csv cut back and read
  checkResumeRepeats(
      " --seed 2 --eval 0 --config " + (cfg / "on.yaml").string(), 4, on, resumed, log,
      [&] { std::ofstream(resumed / "settle-greedy.csv", std::ios::app) << "3,0\n"; });
  CHECK(lines(resumed / "settle-greedy.csv") == lines(on / "settle-greedy.csv"));
  for (const fs::path& p : {cfg, on, off, resumed, log}) fs::remove_all(p);
}

TEST_CASE(
    "aegsbfn-stamping: the best evaluation is the one that stamps longest, not the one with the "
    "higher return",
    "[stamping]") {
  const fs::path out = freshDir("best"), log = freshDir("best-log");
  REQUIRE(runLogged("--trials 8 --seed 3 --eval 1 --eval-every 1 --out " + out.string(), log) == 0);
  // Oracle: replay evaluations.csv, keeping a row only when it is strictly
  // longer (same success rate 0: no trial of 8 stamps), or as long with a higher return.
  const auto rows = lines(out / "evaluations.csv");
  REQUIRE(rows.size() == 1 + 8);
  double bestLength = -1.0, bestReturn = -1e300;
  std::string bestTrial;
  double maxReturn = -1e300;
  std::string maxReturnTrial;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto c = cells(rows[k]);
    REQUIRE(c.size() == 8);
    REQUIRE(c[5] == "0");
    const double ret = std::stod(c[2]), length = std::stod(c[4]);
    const bool better = length > bestLength || (length == bestLength && ret > bestReturn);
    INFO(rows[k]);
    CHECK(c[7] == (better ? "1" : "0"));
    if (better) {
      bestLength = length;
      bestReturn = ret;
      bestTrial = c[1];
    }
    if (ret > maxReturn) {
      maxReturn = ret;
      maxReturnTrial = c[1];
    }
  }
  CHECK(maxReturnTrial != bestTrial);  // the seed is one where the two rankings disagree
  const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());
  CHECK(summary["best_eval_trial"].as<std::string>() == bestTrial);
  CHECK(fs::exists(out / "checkpoints/checkpoint-best.aegc"));
  fs::remove_all(out);
  fs::remove_all(log);
}

TEST_CASE("aegsbfn-stamping: the baselines, a short run's outputs and bad input", "[stamping]") {
  const fs::path scripted = freshDir("scripted");
  REQUIRE(run("--policy scripted --out " + scripted.string()) == 0);
  auto rows = lines(scripted / "trials.csv");
  REQUIRE(rows.size() == 2);
  auto c = cells(rows[1]);
  CHECK(c[1] == "stamped");
  CHECK(c[3] == "17.90");
  CHECK(fs::exists(scripted / "steps-trial-00001.csv"));
  CHECK(lines(scripted / "steps-trial-00001.csv").size() == 1791);

  const fs::path hold = freshDir("hold");
  REQUIRE(run("--policy hold --out " + hold.string()) == 3);
  c = cells(lines(hold / "trials.csv")[1]);
  CHECK(c[1] == "fell");
  CHECK(c[4] == "right");

  const fs::path learn = freshDir("learn");
  REQUIRE(run("--trials 3 --seed 2 --out " + learn.string()) == 0);
  CHECK(lines(learn / "monitor.csv").size() == 2 + 3);
  CHECK(lines(learn / "trials.csv").size() == 1 + 3);
  std::ifstream sj(learn / "summary.json");
  std::stringstream summary;
  summary << sj.rdbuf();
  CHECK_THAT(summary.str(), Catch::Contains("\"mean_time_to_fall_last_100\""));
  CHECK_THAT(summary.str(), Catch::Contains("\"successes\": 0"));  // trials that stamped 17.9 s
  CHECK_THAT(summary.str(), Catch::Contains("\"non_finite_action_trials\": 0"));
  CHECK_THAT(summary.str(), Catch::Contains("\"ik_not_converged\": 0"));
  // The l column of monitor.csv is the steps survived = trials.csv's steps.
  const auto mon = lines(learn / "monitor.csv");
  const auto tri = lines(learn / "trials.csv");
  for (int k = 0; k < 3; ++k) {
    const auto m = cells(mon[std::size_t(k) + 2]);
    CHECK(m[1] == cells(tri[std::size_t(k) + 1])[2]);
  }

  CHECK(run("--policy walk") == 2);
  CHECK(run("--trials 1 --config /nonexistent.yaml") == 2);
  const fs::path bad = freshDir("bad");
  fs::create_directories(bad);
  std::ofstream(bad / "c.yaml") << "task:\n  u_max: 0.001\n";
  CHECK(run("--trials 1 --config " + (bad / "c.yaml").string()) == 2);  // agent.u_max owns it
  CHECK(run("--visualize --trials 1") == 2);
  for (const fs::path& p : {scripted, hold, learn, bad}) fs::remove_all(p);
}

TEST_CASE(
    "aegsbfn-stamping: task.model_file and task.gait_file choose the files, checked before the "
    "run and hashed into the run identity",
    "[stamping]") {
  const fs::path models = freshDir("models"), a = freshDir("model-default"),
                 b = freshDir("model-copy"), none = freshDir("model-none"),
                 log = freshDir("model-log");
  fs::create_directories(models);
  const fs::path shipped = fs::path(AEGSBFN_MODEL_DIR) / "hoap1";
  fs::copy_file(shipped / "hoap1.urdf", models / "robot.urdf");
  fs::copy_file(shipped / "stamping_gait.csv", models / "gait.csv");
  auto config = [&](const std::string& name, const std::string& model, const std::string& gait) {
    std::ofstream(models / name) << "task:\n  model_file: " << model << "\n  gait_file: " << gait
                                 << "\n";
    return " --config " + (models / name).string();
  };
  const std::string copy =
      config("copy.yaml", (models / "robot.urdf").string(), (models / "gait.csv").string());
  REQUIRE(runLogged("--trials 1 --seed 2 --eval 0 --out " + a.string(), log) == 0);
  REQUIRE(runLogged("--trials 1 --seed 2 --eval 0" + copy + " --out " + b.string(), log) == 0);
  CHECK(monitorRowsWithoutTime(b / "monitor.csv") == monitorRowsWithoutTime(a / "monitor.csv"));
  CHECK(lines(b / "trials.csv") == lines(a / "trials.csv"));
  const std::string ida = fileText(a / "run-identity.txt"), idb = fileText(b / "run-identity.txt");
  CHECK_THAT(ida, Catch::Contains("model_file[0] = " + (shipped / "hoap1.urdf").string()));
  CHECK_THAT(ida, Catch::Contains("model_file[1] = " + (shipped / "stamping_gait.csv").string()));
  CHECK_THAT(idb, Catch::Contains("model_file[0] = " + (models / "robot.urdf").string()));
  CHECK_THAT(idb, Catch::Contains("model_file[1] = " + (models / "gait.csv").string()));

  const std::string missing = (models / "missing.csv").string();
  CHECK(runLogged("--trials 1" + config("missing.yaml", (models / "robot.urdf").string(), missing) +
                      " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log), Catch::Contains("task.gait_file = " + missing +
                                            ": cannot read the file: No such file or directory"));
  CHECK(runLogged("--trials 1" + config("folder.yaml", models.string(), missing) + " --out " +
                      none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log),
             Catch::Contains("task.model_file = " + models.string() + ": a folder, not a file"));
  std::ofstream(models / "short.csv") << "t,waist_y\n0.00,0\n";
  CHECK(runLogged("--trials 1" +
                      config("short.yaml", (models / "robot.urdf").string(),
                             (models / "short.csv").string()) +
                      " --out " + none.string(),
                  log) == 2);
  CHECK_THAT(fileText(log), Catch::Contains("task.gait_file: readStampingGait: " +
                                            (models / "short.csv").string()));
  CHECK_FALSE(fs::exists(none));
  for (const fs::path& p : {models, a, b, log}) fs::remove_all(p);
}

TEST_CASE("aegsbfn-runs: the stamping's repetitions, one folder per (seed, method)",
          "[stamping][program]") {
  const fs::path out = freshDir("runs"), log = out.string() + ".stdout";
  const std::string cmd = std::string(AEGSBFN_RUNS_EXE) +
                          " --program aegsbfn-stamping --seeds 3-4 --methods ae,a --jobs 2 --out " +
                          out.string() + " -- --trials 1 --eval 0 >" + log.string() + " 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  for (const char* method : {"ae", "a"})
    for (int seed : {3, 4}) {
      const fs::path dir = out / method / ("seed-00" + std::to_string(seed));
      INFO(dir.string());
      const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());  // JSON is YAML
      CHECK(summary["program"].as<std::string>() == "aegsbfn-stamping");
      CHECK(summary["growth"].as<std::string>() == std::string(method));
      CHECK(summary["seed"].as<int>() == seed);
      CHECK(summary["trials"].as<int>() == 1);
      CHECK(lines(dir / "trials.csv").size() == 2);
    }
  fs::remove_all(out);
  fs::remove(log);
}
