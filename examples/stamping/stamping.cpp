// aegsbfn-stamping: the paper's second experiment (Kanoh & Itoh 2007,
// §4.2): the 3-D HOAP-1 marks time, its feet moved up and down by inverse
// kinematics (eqs. 17-19) from a gait template, while an actor-critic over
// AE-GSBFN (or A-GSBFN, --growth a) networks learns the lateral waist
// motion p(t) that keeps it from falling (StampingTask, stamping_task.hpp).
//
// Defaults: the paper's learner parameters: gamma 0.9, alpha 0.1, beta
// 0.02, lambda 0.6, dt 0.01 s, M = diag(2.0, 1.1) x 10 for actor and
// critic, delta_max 0.5, a_min 0.135, T_add 1 s, eta 0.9, xi_max 5, T_erase
// 2 s, k0 0.01, w0 0.003; 1000 trials (the paper's Figs. 13-16 are at
// trial 986). Ours (the chapter does not give them; docs/stamping.md):
// u_max 2.5 mm per step, low-pass Gaussian exploration noise, the waist
// height, the servo gains and the fall test. Options that are ours, off by
// default: task.observe_phase (the gait phase in the state, 22-D),
// task.waist_z_action (the waist's height as a second action), the success
// settling (noise.settle_*, common/settling_run.hpp).
//
// --policy scripted runs one trial of the template's ideal lateral motion,
// open loop; --policy hold one trial with p kept at p(0); both print the
// outcome and write trials.csv, steps-trial-00001.csv and the trajectory
// into --out (exit status 0 if the trial stamps the full 17.9 s, 3 if not).
// --replay CHECKPOINT runs one greedy trial of a saved agent the same way;
// --visualize shows it in the Simbody visualizer.
//
// Extra outputs of a learning run in --out: trials.csv (one row per trial:
// outcome, time to fall, fall direction, p range, the idle foot's peak
// clearance in each of the 12 steps, IK problems), steps-trial-NNNNN.csv
// (per step: p, the ideal p, right hip roll measured and ideal, trunk roll,
// idle-foot clearance, reward) and trajectory-trial-NNNNN.csv for the first
// trial, every task.log_every-th and the last; settle-greedy.csv with the
// greedy-gated settling.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "common/episode.hpp"
#include "common/learning_program.hpp"
#include "common/model_files.hpp"
#include "common/settling_run.hpp"
#include "common/trials_csv.hpp"
#include "stamping/stamping_task.hpp"

namespace {

using aegsbfn::examples::AgentConfig;
using aegsbfn::examples::JsonObject;
using aegsbfn::examples::ParameterTable;
using aegsbfn::examples::RunConfig;
using aegsbfn::examples::StampingTask;

/// Header of trials.csv (times s, p m, clearances m).
std::string trialsHeader() {
  std::string h = "trial,outcome,steps,time_s,fall_direction,p_min,p_max";
  for (int k = 1; k <= 12; ++k) h += ",clearance_" + std::to_string(k);
  return h +
         ",ik_not_converged,ik_singular,ik_joint_limit,action_clips,p_clamps,z_min,z_max,z_clamps";
}

template <class Task>
std::string trialRow(std::uint64_t trial, const Task& t) {
  const auto& s = t.trialStats();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%llu,%s,%lld,%.2f,%s,%.6f,%.6f",
                static_cast<unsigned long long>(trial), toString(t.outcome()),
                static_cast<long long>(t.steps()), double(t.steps()) * t.params().dt,
                toString(t.direction()), s.pMin, s.pMax);
  std::string row = buf;
  for (double c : s.clearance) {
    std::snprintf(buf, sizeof buf, ",%.5f", c);
    row += buf;
  }
  std::snprintf(buf, sizeof buf, ",%llu,%llu,%llu,%llu,%llu,%.6f,%.6f,%llu",
                static_cast<unsigned long long>(s.ik.notConverged),
                static_cast<unsigned long long>(s.ik.singular),
                static_cast<unsigned long long>(s.ik.jointLimit),
                static_cast<unsigned long long>(s.actionClips),
                static_cast<unsigned long long>(s.pClamps), s.zMin, s.zMax,
                static_cast<unsigned long long>(s.zClamps));
  return row + buf;
}

template <class Task>
void writeStepLog(const std::filesystem::path& file, const Task& t) {
  std::ofstream out(file, std::ios::trunc);
  out << "t,p,p_ideal,r_hip_roll,r_hip_roll_ideal,trunk_roll,idle_clearance,reward,waist_z\n";
  char buf[220];
  for (const auto& r : t.stepLog()) {
    std::snprintf(buf, sizeof buf, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", r.t, r.p,
                  r.pIdeal, r.rightHipRoll, r.rightHipRollIdeal, r.trunkRoll, r.clearance, r.reward,
                  r.waistZ);
    out << buf;
  }
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string numbered(const char* stem, std::uint64_t trial) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s-trial-%05llu.csv", stem,
                static_cast<unsigned long long>(trial));
  return buf;
}

template <class Task>
struct BasicStampingSetup;

/// The paper's build (20-D state, 1-D action) runs the 22-D build when
/// task.observe_phase is set and the 2-D action build when
/// task.waist_z_action is (variant()).
template <class Task>
struct StampingVariant {};
template <>
struct StampingVariant<StampingTask> {
  using Variants = std::tuple<BasicStampingSetup<aegsbfn::examples::PhaseStampingTask>,
                              BasicStampingSetup<aegsbfn::examples::WaistZStampingTask>>;
};

template <class Task>
struct BasicStampingSetup : StampingVariant<Task> {
  using TaskType = Task;
  // Low-pass noise, unscaled by the value (noise.v1 <= noise.v0): the draws
  // and the checkpoint record are LowPassNoise's; the type adds the trial
  // scale that the success settling sets.
  using Noise = aegsbfn::ValueScaledLowPassNoise;
  static constexpr int StateDim = Task::kStateDim;
  static constexpr int ActionDim = Task::kActionDim;
  static constexpr bool kObservesPhase = std::is_same_v<Task, aegsbfn::examples::PhaseStampingTask>;
  static constexpr bool kWaistZ = std::is_same_v<Task, aegsbfn::examples::WaistZStampingTask>;
  // The best evaluation is the one that stamps longest: under either reward
  // every running step costs, so a higher return can be an earlier fall.
  static constexpr aegsbfn::examples::EvalRanking evalRanking =
      aegsbfn::examples::EvalRanking::Length;
  static constexpr const char* program = "aegsbfn-stamping";
  static constexpr const char* summary =
      "HOAP-1 (3-D Simbody model) marks time: the feet move by inverse kinematics from a gait "
      "template and an actor-critic with AE-GSBFN networks learns the lateral waist motion that "
      "keeps the balance, the paper's second experiment (success: no fall in the 17.9 s trial).";

  typename Task::Params task{.observePhase = kObservesPhase, .waistZAction = kWaistZ};
  // sigma 0.3 (ours): with 1.0 seed 1 drifts to a policy that throws the waist
  // left and falls within 0.5 s (docs/stamping.md).
  Noise::Params noise{.lowPass = {.sigma = 0.3, .tau = 0.1}};
  /// Exploration that settles as the controller stamps (common/settling_run.hpp;
  /// ours): off by default (floor 1), the paper's learner.
  aegsbfn::examples::SettlingConfig settling;
  aegsbfn::examples::SettlingRun settlingRun;
  std::int64_t logEvery = 100;
  std::string policy = "learn";
  AgentConfig agent = [] {
    AgentConfig c;  // gamma, alpha, beta, lambda, dt are the paper's (the library's defaults)
    // 2.5 mm per step (ours), for p and, with the waist-z action, for z
    c.learner.actor.uMax = {aegsbfn::examples::StampingParams{}.uMax};
    c.actorShape.clear();
    for (int k = 0; k < 10; ++k) c.actorShape.insert(c.actorShape.end(), {2.0, 1.1});
    // The phase's sin and cos (ours): along the phase alone a unit's
    // activation falls to a_min 0.2 s (a thirteenth of the gait cycle) away.
    if (kObservesPhase) c.actorShape.insert(c.actorShape.end(), {4.0, 4.0});
    c.criticShape = c.actorShape;
    c.growth.allocation.aMin = 0.135;
    c.growth.tErase = 2.0;
    c.gridLower.assign(StateDim, -0.5);
    c.gridUpper.assign(StateDim, 0.5);
    c.gridCounts.assign(StateDim, 1.0);
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 1000;
    r.evalEpisodes = 1;
    return r;
  }();
  std::optional<std::string> replay;
  bool visualize = false;
  std::optional<aegsbfn::examples::TrialsCsv> trialsCsv;
  std::vector<double> times;  // time to fall of every trial of the run (kept rows on --resume)

  void declare(ParameterTable& t) {
    t.add("task.model_file", &task.modelFile,
          "robot URDF, a relative path from the working directory (default: the project's "
          "models/hoap1/hoap1.urdf)");
    t.add("task.gait_file", &task.gaitFile,
          "gait template CSV (default: the project's models/hoap1/stamping_gait.csv)");
    t.retire("task.dt", "the control period is agent.dt (it must equal the template's rows)");
    t.retire("task.u_max", "the largest change of p per step is agent.u_max");
    t.add("task.p_max", &task.pMax, "largest |p|, m");
    t.add("task.waist_height", &task.waistHeight, "pelvis (hip line) above the floor, m");
    t.add("task.waist_x", &task.waistX, "pelvis forward of the ankles, m");
    t.add("task.foot_y", &task.footY, "|y| of each sole under the hips, m");
    t.add("task.reward_weight", &task.rewardWeight, "eq. 22 reading: r = -w |p(t) - p(0)|");
    t.add("task.reward_reference", &task.rewardReference,
          "what the running reward measures p against: start (p(0), the eq. 22 reading) or "
          "template (the template's ideal lateral waist position at that instant; ours)");
    t.add("task.fall_reward", &task.fallReward, "reward of the fall step");
    t.add("task.observe_phase", &task.observePhase,
          "add the template's gait phase to the state as its sin and cos (22-D; ours); the "
          "actor and critic shapes then need 22 entries (the default gives the phase 4.0)");
    t.add("task.waist_z_action", &task.waistZAction,
          "add the waist's height offset z as a second action, u_z its change per step "
          "(|u_z| <= agent.u_max; ours, the chapter's future work)");
    t.add("task.waist_z_min", &task.waistZMin, "waist-z action: lowest z (<= 0), m");
    t.add("task.waist_z_max", &task.waistZMax, "waist-z action: highest z (>= 0), m");
    t.add("task.max_roll", &task.maxRoll, "|trunk roll| above it is a fall, rad");
    t.add("task.max_pitch", &task.maxPitch, "|trunk pitch| above it is a fall, rad");
    t.add("task.min_waist_height", &task.minWaistHeight, "waist below it is a fall, m");
    t.add("task.k0", &task.k0, "IK damping k0 (eq. 19)");
    t.add("task.w0", &task.w0, "IK manipulability threshold w0 (eq. 19), m^3");
    t.add("task.ik_singular_w", &task.ikSingularW,
          "manipulability below which an IK solution counts as singular, m^3");
    t.add("task.leg_kp", &task.legKp, "servo stiffness of the 12 leg joints, N m/rad");
    t.add("task.leg_kd", &task.legKd, "servo damping of the 12 leg joints, N m s/rad");
    t.add("task.log_every", &logEvery,
          "write the step log and trajectory of every Nth trial (0: none; first and last always)");
    t.add("noise.sigma", &noise.lowPass.sigma, "low-pass noise: stationary sd, pre-squash units");
    t.add("noise.tau", &noise.lowPass.tau, "low-pass noise: filter time constant, s");
    settling.declare(t);
  }

  /// Validates the settling parameters (makeAgent validates the noise's).
  void checkNoise() const { settling.validate(); }

  /// The build the config selects (StampingVariant): -1 this one, 0 the
  /// phase, 1 the waist-z action. Throws UsageError when both are set.
  [[nodiscard]] int variant() const {
    if (task.observePhase && task.waistZAction)
      throw aegsbfn::examples::UsageError(
          "task.observe_phase and task.waist_z_action: the two together are not built; set one");
    return task.observePhase ? 0 : task.waistZAction ? 1 : -1;
  }

  void addFlags(CLI::App& app) {
    app.add_option("--policy", policy,
                   "learn (default), or a baseline trial without learning: scripted (the "
                   "template's ideal lateral motion, open loop) or hold (p stays at p(0))")
        ->check(CLI::IsMember({"learn", "scripted", "hold"}));
    app.add_option("--replay", replay,
                   "run one greedy trial of this agent checkpoint instead of learning; print the "
                   "outcome and write its logs (into --out, else the current folder)")
        ->check(CLI::ExistingFile);
    app.add_flag("--visualize", visualize,
                 "with --replay or --policy: show the trial in the Simbody visualizer");
  }

  /// The task: the model files' paths made absolute (resolvedModelPath, so
  /// config.yaml and the run identity name the files read), each file read
  /// (a missing or bad one is named by its key). The task's control period
  /// and its clip of u are the agent's (agent.dt, agent.u_max: one owner
  /// each; eq. 1 keeps every action within u_max, and the clip guards the
  /// task's input with the same value).
  [[nodiscard]] Task makeTask() {
    task.modelFile = aegsbfn::examples::resolvedModelPath(task.modelFile);
    task.gaitFile = aegsbfn::examples::resolvedModelPath(task.gaitFile);
    aegsbfn::examples::bindToAgent(agent, task.dt, task.uMax, "the largest change of p per step");
    if (logEvery < 0)
      throw std::invalid_argument("task.log_every must be >= 0, got " + std::to_string(logEvery));
    task.validate();
    (void)aegsbfn::examples::readModelFile(
        "task.model_file", task.modelFile,
        [](const std::string& p) { return aegsbfn::readUrdf(p); });
    (void)aegsbfn::examples::readModelFile(
        "task.gait_file", task.gaitFile,
        [&](const std::string& p) { return aegsbfn::examples::readStampingGait(p, task.dt); });
    Task t(task);
    t.setRecording(true);
    return t;
  }

  /// The files of the run identity (their content is hashed into it).
  [[nodiscard]] std::vector<std::string> modelFiles() const {
    return {task.modelFile, task.gaitFile};
  }

  /// Writes one trial's outputs into `dir` and prints its outcome.
  void reportSingle(const Task& t, const std::filesystem::path& dir,
                    const std::string& what) const {
    std::filesystem::create_directories(dir);
    {
      std::ofstream f(dir / "trials.csv", std::ios::trunc);
      f << trialsHeader() << '\n' << trialRow(1, t) << '\n';
      if (!f) throw std::runtime_error("cannot write " + (dir / "trials.csv").string());
    }
    writeStepLog(dir / numbered("steps", 1), t);
    t.recording()->writeCsv((dir / numbered("trajectory", 1)).string());
    const auto& s = t.trialStats();
    std::cout << what << ": " << toString(t.outcome()) << " after " << double(t.steps()) * task.dt
              << " s (of " << double(t.maxSteps()) * task.dt << " s), fall direction "
              << toString(t.direction()) << ", p in [" << s.pMin << ", " << s.pMax << "] m";
    if (kWaistZ) std::cout << ", z in [" << s.zMin << ", " << s.zMax << "] m";
    std::cout << ", idle-foot peak clearance per step (mm):";
    for (double c : s.clearance) std::cout << ' ' << std::round(c * 10000.0) / 10.0;
    // The returns show what the reward asks of a learner: under the eq. 22
    // reading a short trial that keeps p still can be worth more than the
    // whole template's sway (docs/stamping.md, "What the reward asks for").
    const double gamma = agent.learner.critic.gamma;
    double total = 0.0, discounted = 0.0, weight = 1.0;
    for (const auto& step : t.stepLog()) {
      total += step.reward;
      discounted += weight * step.reward;
      weight *= gamma;
    }
    std::cout << "; IK solves " << s.ik.solves << ", not converged " << s.ik.notConverged
              << ", singular " << s.ik.singular << ", joint limit " << s.ik.jointLimit
              << "; return " << total << ", discounted at agent.gamma = " << gamma << ": "
              << discounted << "; logs in " << dir.string() << "\n";
  }

  template <class Agent>
  std::optional<int> beforeTraining(Agent& a, Task& t,
                                    const std::optional<std::filesystem::path>& out) {
    if (!replay && policy == "learn") {
      if (visualize) throw aegsbfn::examples::UsageError("--visualize needs --replay or --policy");
      if (out) {
        trialsCsv.emplace(*out, trialsHeader(), a.counters().trials);  // cut back on --resume
        // The kept rows' times (the fourth column) feed the summary's last-100 mean.
        for (const std::string& line : trialsCsv->keptRows()) {
          std::stringstream row(line);
          std::string cell[4];
          for (auto& c : cell) std::getline(row, c, ',');
          times.push_back(std::stod(cell[3]));
        }
      }
      settlingRun.begin(settling, a, out);
      return std::nullopt;
    }
    if (replay && policy != "learn")
      throw aegsbfn::examples::UsageError("--replay and --policy " + policy +
                                          " exclude each other");
    if (replay) aegsbfn::io::loadAgentCheckpoint(*replay, a);
    if (visualize) aegsbfn::examples::openVisualizerOrSay(t.plant(), program);
    (void)aegsbfn::examples::runEpisode(t, run.seed, [&](const typename Task::State& s) {
      if (replay) return typename Task::Action(a.greedyAction(s));
      if (policy == "scripted") return typename Task::Action(t.idealAction());
      return typename Task::Action(Task::Action::Zero());  // hold
    });
    const std::string what = replay ? "replay of " + *replay + " (" +
                                          std::to_string(a.counters().trials) + " trials learned)"
                                    : "policy " + policy;
    reportSingle(t, out ? *out : std::filesystem::path("."), what);
    return t.success() ? 0 : 3;
  }

  /// The stop rule (run.stop_when_kept, common/settling_run.hpp).
  [[nodiscard]] bool learningDone() const noexcept { return settlingRun.kept(); }

  template <class Agent>
  void afterTrial(Agent& a, Task& t, const aegsbfn::TrialStats& s,
                  const std::optional<std::filesystem::path>& out) {
    const std::uint64_t trial = s.trial + 1;
    times.push_back(double(t.steps()) * task.dt);
    if (out) {
      if (trialsCsv) trialsCsv->append(trialRow(trial, t));
      const bool every = logEvery > 0 && trial % std::uint64_t(logEvery) == 0;
      const bool last = std::int64_t(trial) == run.trials || settlingRun.mayStopAfter(trial);
      if (every || trial == 1 || last) {
        writeStepLog(*out / numbered("steps", trial), t);
        t.recording()->writeCsv((*out / numbered("trajectory", trial)).string());
      }
    }
    settlingRun.afterTrial(a, t, s, run.seed);  // last: a greedy episode replaces t's logs
  }

  /// The IK counts of the whole run: this invocation's task's plus those of
  /// the trials before a --resume (from the checkpoint's run counters).
  [[nodiscard]] aegsbfn::examples::IkCounts runIkCounts(const Task& t) const {
    aegsbfn::examples::IkCounts c = t.ikCounts();
    return c += ikBefore;
  }
  void addRunCounters(std::vector<std::pair<std::string, std::uint64_t>>& c, const Task& t) const {
    const aegsbfn::examples::IkCounts ik = runIkCounts(t);
    for (const auto& [key, member] : aegsbfn::examples::kIkCountKeys)
      c.emplace_back(key, ik.*member);
  }
  void restoreRunCounters(const std::map<std::string, std::uint64_t>& c) {
    for (const auto& [key, member] : aegsbfn::examples::kIkCountKeys) ikBefore.*member = c.at(key);
  }
  aegsbfn::examples::IkCounts ikBefore;  ///< of the trials before a --resume

  void addSummary(JsonObject& j, const Task& t) const {
    double last = std::nan("");
    if (!times.empty()) {
      const std::size_t n = std::min<std::size_t>(100, times.size());
      double sum = 0.0;
      for (std::size_t i = times.size() - n; i < times.size(); ++i) sum += times[i];
      last = sum / double(n);
    }
    const aegsbfn::examples::IkCounts ik = runIkCounts(t);
    j.add("trial_seconds", double(t.maxSteps()) * task.dt).add("mean_time_to_fall_last_100", last);
    for (const auto& [key, member] : aegsbfn::examples::kIkCountKeys)
      j.add(key, static_cast<unsigned long long>(ik.*member));
    j.add("noise", "low-pass Gaussian").add("noise_trial_scale", settlingRun.scale());
  }
};

}  // namespace

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<BasicStampingSetup<StampingTask>>(argc, argv);
}
