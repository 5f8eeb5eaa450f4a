// aegsbfn-standup: the paper's first experiment (Kanoh & Itoh 2007, §4.1):
// the sagittal HOAP-1 model learns to stand up from a chair with an
// actor-critic over AE-GSBFN (or A-GSBFN, --growth a) networks.
//
// Defaults: the paper's learner parameters (ALGORITHM.md §5): gamma 0.9,
// alpha 0.1, beta 0.02, lambda 0.6, dt 0.01 s, u_max = pi/36, M = diag(1,
// 0.57, 1, 0.57, 1, 0.57, 1, 0.57) for actor and critic, delta_max 0.5,
// a_min 0.4, T_add 1 s, eta 0.9, xi_max 5, T_erase 3 s. What the chapter
// does not give is ours, chosen so that this model can stand up (each
// choice measured, docs/reproducing.md "Fifth session" and "Sixth
// session"): a leaned seated start pressed onto the seat (the knee target
// 0.05 rad more flexed than the posture), servo kp 100 N m/rad, targets
// kept from passing the upright stance (hip <= 0, ankle <= -0.04 rad), and
// low-pass Gaussian noise (Morimoto & Doya; sigma 0.3 pre-squash, tau
// 0.1 s) scaled down where the critic's value is high
// (value_scaled_low_pass_noise.hpp).
// presets/paper-model.yaml restores the earlier defaults (the plain plant,
// feet drawn back, sigma 1.0 unscaled noise).
// Task parameters and their readings: docs/standup.md.
//
// Extra outputs in --out: trajectory-trial-NNNNN.csv of the first successful
// trial, of every --trajectory-every-th trial and of the last trial, and
// trials.csv, one row of diagnostics per trial (StandUpTrialStats and the
// outcome class; docs/standup.md), cut back and continued on --resume.
// --replay CHECKPOINT runs one greedy trial of a saved agent, prints the
// outcome, writes the trajectory CSV (--out, default replay.csv) and, with
// --visualize, shows it in the Simbody visualizer.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "common/learning_program.hpp"
#include "standup/standup_task.hpp"
#include "standup/value_scaled_low_pass_noise.hpp"

namespace {

using aegsbfn::examples::AgentConfig;
using aegsbfn::examples::JsonObject;
using aegsbfn::examples::ParameterTable;
using aegsbfn::examples::RunConfig;
using aegsbfn::examples::StandUpOutcome;
using aegsbfn::examples::StandUpTask;

/// Header of trials.csv (one row per trial; times in s, angles in rad,
/// heights in m; seat_left_s = -1: the seat was never left; mean_abs_action:
/// mean |u_j| / u_max; actor_weight_max: the largest |w_ij| of the actor
/// network after the trial, pre-squash units).
constexpr const char* kTrialsHeader =
    "trial,outcome,steps,max_chest_height,seat_left_s,off_seat_s,longest_standing_s,"
    "max_trunk_pitch,min_trunk_pitch,end_chest_height,end_trunk_pitch,mean_abs_action,"
    "actor_weight_max";

/// Keeps the header and the first `rows` data rows of a trials.csv (resume);
/// a missing file becomes a header alone.
void cutTrialsCsv(const std::filesystem::path& file, std::uint64_t rows) {
  std::vector<std::string> kept;
  {
    std::ifstream in(file);
    std::string line;
    while (kept.size() < rows + 1 && std::getline(in, line)) kept.push_back(line);
  }
  if (kept.empty()) kept.emplace_back(kTrialsHeader);
  if (kept.size() != rows + 1)
    throw std::runtime_error(file.string() + " holds " + std::to_string(kept.size() - 1) +
                             " rows, fewer than the checkpoint's " + std::to_string(rows) + " trials");
  std::ofstream out(file, std::ios::trunc);
  for (const std::string& l : kept) out << l << '\n';
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string trajectoryName(std::uint64_t trial) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "trajectory-trial-%05llu.csv", static_cast<unsigned long long>(trial));
  return buf;
}

struct StandUpSetup {
  using TaskType = StandUpTask;
  using Noise = aegsbfn::examples::ValueScaledLowPassNoise;
  static constexpr int StateDim = 8;
  static constexpr int ActionDim = 3;
  static constexpr const char* program = "aegsbfn-standup";
  static constexpr const char* summary =
      "HOAP-1 (sagittal Simbody model) learns to stand up from a chair: actor-critic with "
      "AE-GSBFN networks, the paper's first experiment (success: standing on the feet alone, "
      "chest within 2 cm of l_stand, for the last 2 s of the 10 s trial).";

  // The experiment's model and start (ours: the chapter does not give them;
  // standUpExperimentParams()); presets/paper-model.yaml restores the plain model.
  StandUpTask::Params task = aegsbfn::examples::standUpExperimentParams();
  Noise::Params noise{
      .sigma = 0.3, .tau = 0.1, .dt = 0.01, .v0 = -6.0, .v1 = -1.0, .minScale = 0.1};
  std::int64_t trajectoryEvery = 500;
  AgentConfig agent = [] {
    AgentConfig c;  // gamma, alpha, beta, lambda, dt and the growth defaults are the paper's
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
  std::optional<std::string> replay;
  bool visualize = false;
  std::optional<std::uint64_t> firstSuccess;
  std::optional<std::ofstream> trialsCsv;

  void declare(ParameterTable& t) {
    t.add("task.dt", &task.dt, "control period, s (must equal agent.dt)");
    t.add("task.trial_seconds", &task.trialSeconds, "trial length t_total, s");
    t.add("task.u_max", &task.uMax, "largest servo-target change per step, rad (clip; = agent.u_max)");
    t.add("task.start_angles", &task.startAngles,
          "seated start: hip pitch, knee, ankle pitch, rad (feet drawn back by default)");
    t.add("task.start_hip_x", &task.startHipX, "start x of the hip centre in the chair frame, m");
    t.add("task.start_trunk_pitch", &task.startTrunkPitch, "start trunk pitch, rad (forward > 0)");
    t.add("task.start_target_offset", &task.startTargetOffset,
          "start servo targets minus start_angles (hip, knee, ankle), rad; held while settling");
    t.add("task.seat_height", &task.seatHeight, "seat-top height, m (0: chair.urdf's 0.108 m)");
    t.add("task.l_stand", &task.lStand, "chest (chest_imu) height standing, m");
    t.add("task.l_down", &task.lDown, "chest height fallen, m; below it the trial fails");
    t.add("task.height_weight", &task.heightWeight,
          "weight of the reward term -(l_stand - y) / (l_stand - l_down)");
    t.add("task.fall_reward", &task.fallReward, "reward of the fall step");
    t.add("task.step_bonus", &task.stepBonus,
          "constant added to the reward of every step that does not fall (0: the reading as is)");
    t.add("task.max_forward_pitch", &task.maxForwardPitch, "trunk pitch above it is a fall, rad");
    t.add("task.max_backward_pitch", &task.maxBackwardPitch,
          "trunk pitch below minus it is a fall, rad");
    t.add("task.success_tolerance", &task.successTolerance, "success: |y - l_stand| at the end, m");
    t.add("task.balance_seconds", &task.balanceSeconds,
          "success: standing on the feet alone for the last this many s");
    t.add("task.servo_kp", &task.servoKp,
          "servo stiffness of the lumped hip, knee and ankle pitch pairs, N m/rad");
    t.add("task.servo_kd", &task.servoKd,
          "servo damping (velocity-loop gain) of the same pairs, N m s/rad");
    t.addOptionalList("task.target_lower", &task.targetLower,
                      "lowest servo targets (hip, knee, ankle), rad; empty: the joint limits");
    t.addOptionalList("task.target_upper", &task.targetUpper,
                      "highest servo targets (hip, knee, ankle), rad; empty: the joint limits");
    t.add("task.trajectory_every", &trajectoryEvery,
          "write the trajectory CSV of every Nth trial (0: none; first success and last always)");
    t.add("noise.sigma", &noise.sigma, "low-pass noise: stationary sd, pre-squash units");
    t.add("noise.tau", &noise.tau, "low-pass noise: filter time constant, s");
    t.add("noise.v0", &noise.v0,
          "value scaling (on when v1 > v0; off by default): full noise where V(s) <= v0");
    t.add("noise.v1", &noise.v1, "value scaling: noise times min_scale where V(s) >= v1");
    t.add("noise.min_scale", &noise.minScale, "value scaling: the smallest factor, in [0, 1]");
  }

  void addFlags(CLI::App& app) {
    app.add_option("--replay", replay,
                   "run one greedy trial of this agent checkpoint instead of learning; print the "
                   "outcome and write its trajectory CSV (into --out, else ./replay.csv)")
        ->check(CLI::ExistingFile);
    app.add_flag("--visualize", visualize, "with --replay: show the trial in the Simbody visualizer");
  }

  [[nodiscard]] StandUpTask makeTask() const {
    if (task.dt != agent.dt)
      throw std::invalid_argument("task.dt = " + std::to_string(task.dt) +
                                  " differs from agent.dt = " + std::to_string(agent.dt));
    if (agent.uMax.size() != 1 || agent.uMax[0] != task.uMax)
      throw std::invalid_argument("agent.u_max must be one value equal to task.u_max = " +
                                  std::to_string(task.uMax));
    if (trajectoryEvery < 0)
      throw std::invalid_argument("task.trajectory_every must be >= 0, got " +
                                  std::to_string(trajectoryEvery));
    StandUpTask t(task);
    t.setRecording(true);
    return t;
  }
  [[nodiscard]] Noise makeNoise(double dt) const {
    Noise::Params p = noise;
    p.dt = dt;
    return Noise(p);
  }

  template <class Agent>
  std::optional<int> beforeTraining(Agent& a, StandUpTask& t,
                                    const std::optional<std::filesystem::path>& out) {
    if (!replay) {
      if (visualize) throw aegsbfn::examples::UsageError("--visualize needs --replay");
      if (out) {
        const std::filesystem::path file = *out / "trials.csv";
        std::filesystem::create_directories(*out);
        const std::uint64_t done = a.counters().trials;  // > 0 after --resume
        if (done > 0) {
          cutTrialsCsv(file, done);
          trialsCsv.emplace(file, std::ios::app);
        } else {
          trialsCsv.emplace(file, std::ios::trunc);
          *trialsCsv << kTrialsHeader << '\n';
        }
        if (!*trialsCsv) throw std::runtime_error("cannot write " + file.string());
      }
      return std::nullopt;
    }
    aegsbfn::io::loadAgentCheckpoint(*replay, a);
    if (visualize && !t.plant().enableVisualizer())
      std::cerr << program << ": visualizer unavailable (" << t.plant().visualizerFailure()
                << "); running headless\n";
    aegsbfn::RandomStream rng(run.seed, aegsbfn::examples::kEvalStream);
    StandUpTask::State s = t.reset(rng);
    double total = 0.0;
    for (;;) {
      const StandUpTask::Action u(a.greedyAction(s));
      const auto tr = t.step(u);
      total += tr.reward;
      if (tr.terminal || tr.truncated) break;
      s = tr.next;
    }
    std::filesystem::path csv = "replay.csv";
    if (out) {
      std::filesystem::create_directories(*out);
      csv = *out / "replay.csv";
    }
    t.recording()->writeCsv(csv.string());
    std::cout << "replay of " << *replay << " (" << a.counters().trials << " trials learned): "
              << toString(t.outcome()) << " after " << double(t.steps()) * task.dt
              << " s, return " << total << ", chest height " << t.observation().chestHeight
              << " m; trajectory " << csv.string() << "\n";
    return t.success() ? 0 : 3;
  }

  template <class Agent>
  void afterTrial(Agent& a, StandUpTask& t, const aegsbfn::TrialStats& s,
                  const std::optional<std::filesystem::path>& out) {
    const std::uint64_t trial = s.trial + 1;
    const bool first = s.success.value_or(false) && !firstSuccess;
    if (first) firstSuccess = trial;
    if (!out) return;
    if (trialsCsv) {
      const auto w = a.actorNetwork().weightMatrix();
      writeTrialRow(trial, t, w.size() > 0 ? double(w.cwiseAbs().maxCoeff()) : 0.0);
    }
    const bool every = trajectoryEvery > 0 && trial % std::uint64_t(trajectoryEvery) == 0;
    const bool last = std::int64_t(trial) == run.trials;
    if (first || every || last || trial == 1) t.recording()->writeCsv((*out / trajectoryName(trial)).string());
  }

  void writeTrialRow(std::uint64_t trial, const StandUpTask& t, double weightMax) {
    const aegsbfn::examples::StandUpTrialStats d = t.trialStats();  // by value: derived per call
    const double dt = task.dt;
    auto seconds = [dt](std::int64_t steps) { return double(steps) * dt; };
    char buf[512];
    std::snprintf(buf, sizeof buf, "%llu,%s,%lld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.6g\n",
                  static_cast<unsigned long long>(trial), toString(t.trialClass()),
                  static_cast<long long>(t.steps()), d.maxChestHeight,
                  d.seatLeftStep < 0 ? -1.0 : seconds(d.seatLeftStep), seconds(d.offSeatSteps),
                  seconds(d.longestStanding), d.maxTrunkPitch, d.minTrunkPitch,
                  t.observation().chestHeight, t.observation().trunkPitch, d.meanAbsAction,
                  weightMax);
    *trialsCsv << buf << std::flush;
    if (!*trialsCsv) throw std::runtime_error("cannot write trials.csv");
  }

  // The run's counters at a checkpoint, restored by --resume (the task's own
  // count only the trials of this invocation), and the model files of the run identity.
  void addRunCounters(std::vector<std::pair<std::string, std::uint64_t>>& c,
                      const StandUpTask& t) const {
    c.emplace_back("action_clips", clipsBefore + std::uint64_t(t.actionClips()));
    c.emplace_back("target_clamps", clampsBefore + std::uint64_t(t.targetClamps()));
    c.emplace_back("first_success_trial", firstSuccess.value_or(0));
  }
  void restoreRunCounters(const std::map<std::string, std::uint64_t>& c) {
    clipsBefore = c.at("action_clips");
    clampsBefore = c.at("target_clamps");
    if (c.at("first_success_trial") > 0) firstSuccess = c.at("first_success_trial");
  }
  [[nodiscard]] std::vector<std::string> modelFiles() const {
    return {task.robotUrdf, task.chairUrdf};
  }
  std::uint64_t clipsBefore = 0, clampsBefore = 0;

  void addSummary(JsonObject& j, const StandUpTask& t) const {
    j.add("action_clips", static_cast<unsigned long long>(clipsBefore + t.actionClips()))
        .add("target_clamps", static_cast<unsigned long long>(clampsBefore + t.targetClamps()))
        .add("noise", noise.v1 > noise.v0 ? "low-pass Gaussian, value-scaled" : "low-pass Gaussian");
  }
};

}  // namespace

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<StandUpSetup>(argc, argv);
}
