// aegsbfn-standup: the paper's first experiment (Kanoh & Itoh 2007, §4.1):
// the sagittal HOAP-1 model learns to stand up from a chair with an
// actor-critic over AE-GSBFN (or A-GSBFN, --growth a) networks.
//
// Defaults and config keys: standup/standup_setup.hpp; docs/standup.md.
//
// Extra outputs in --out: trajectory-trial-NNNNN.csv of the first successful
// trial, of every --trajectory-every-th trial and of the last trial, and
// trials.csv, one row of diagnostics per trial (StandUpTrialStats and the
// outcome; docs/standup.md), cut back and continued on --resume.
// --replay CHECKPOINT runs one greedy trial of a saved agent, prints the
// outcome, writes the trajectory CSV (--out, default replay.csv) and, with
// --visualize, shows it in the Simbody visualizer.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "common/episode.hpp"
#include "common/learning_program.hpp"
#include "common/settling_run.hpp"
#include "common/trials_csv.hpp"
#include "standup/standup_setup.hpp"
#include "standup/standup_task.hpp"

namespace {

using aegsbfn::Index;
using aegsbfn::examples::JsonObject;
using aegsbfn::examples::ParameterTable;
using aegsbfn::examples::StandUpOutcome;
using aegsbfn::examples::StandUpStatus;
using aegsbfn::examples::StandUpTask;

/// Header of trials.csv (one row per trial; times in s, angles in rad,
/// heights in m; seat_left_s = -1: the seat was never left; mean_abs_action:
/// mean |u_j| / u_max; actor_weight_max: the largest |w_ij| of the actor
/// network after the trial, pre-squash units).
constexpr const char* kTrialsHeader =
    "trial,outcome,steps,max_chest_height,seat_left_s,off_seat_s,longest_standing_s,"
    "max_trunk_pitch,min_trunk_pitch,end_chest_height,end_trunk_pitch,mean_abs_action,"
    "actor_weight_max";

std::string trajectoryName(std::uint64_t trial) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "trajectory-trial-%05llu.csv",
                static_cast<unsigned long long>(trial));
  return buf;
}

/// aegsbfn-standup: the keys and defaults of StandUpSetup with the program's
/// hooks (replay, inspection, trials.csv, trajectories, success settling,
/// perturbed evaluation).
struct StandUpProgram : aegsbfn::examples::StandUpSetup {
  aegsbfn::examples::SettlingRun settlingRun;
  std::optional<std::string> perturbedFlag;               ///< --eval-perturbed (run.eval_perturbed)
  Eigen::Vector3d targetLower = Eigen::Vector3d::Zero();  ///< of makeTask()'s task
  Eigen::Vector3d targetUpper = Eigen::Vector3d::Zero();
  std::optional<std::string> replay;
  std::vector<std::string> inspect;
  bool visualize = false;
  std::optional<std::uint64_t> firstSuccess;
  std::optional<aegsbfn::examples::TrialsCsv> trialsCsv;

  void applyFlags(ParameterTable& t) {
    if (perturbedFlag) t.setFromText("run.eval_perturbed", *perturbedFlag, "--eval-perturbed");
  }

  void addFlags(CLI::App& app) {
    app.add_option("--replay", replay,
                   "run one greedy trial of this agent checkpoint instead of learning; print the "
                   "outcome and write its trajectory CSV (into --out, else ./replay.csv)")
        ->check(CLI::ExistingFile);
    app.add_flag("--visualize", visualize,
                 "with --replay: show the trial in the Simbody visualizer");
    app.add_option("--eval-perturbed", perturbedFlag,
                   "greedy episodes from perturbed starts after learning (and with --replay), "
                   "ranges task.perturb_*; their success rate goes into summary.json "
                   "(run.eval_perturbed; 0: none)");
    app.add_option("--inspect", inspect,
                   "diagnose these agent checkpoints of one run (oldest first) instead of "
                   "learning: one CSV row each on stdout (inspect.csv in --out): the greedy "
                   "trial, value, action and units at the standing state, the units eliminated "
                   "since the previous file and the units a standing dwell would eliminate "
                   "(docs/standup.md, \"Diagnosing\")")
        ->check(CLI::ExistingFile);
  }

  [[nodiscard]] StandUpTask makeTask() {
    StandUpTask t = StandUpSetup::makeTask();
    t.setRecording(true);
    targetLower = t.targetLower();
    targetUpper = t.targetUpper();
    return t;
  }

  template <class Agent>
  std::optional<int> beforeTraining(Agent& a, StandUpTask& t,
                                    const std::optional<std::filesystem::path>& out) {
    if (!inspect.empty() || replay) t.setEvaluation(true);  // from the evaluations' start
    if (!inspect.empty()) return inspectCheckpoints(a, t, out);
    if (!replay) {
      settlingRun.begin(settling, a, out);
      if (visualize) throw aegsbfn::examples::UsageError("--visualize needs --replay");
      if (out) trialsCsv.emplace(*out, kTrialsHeader, a.counters().trials);  // cut back on --resume
      return std::nullopt;
    }
    aegsbfn::io::loadAgentCheckpoint(*replay, a);
    if (visualize) aegsbfn::examples::openVisualizerOrSay(t.plant(), program);
    const double total = aegsbfn::examples::runEpisode(t, run.seed, [&](const auto& s) {
                           return a.greedyAction(s);
                         }).totalReturn;
    std::filesystem::path csv = "replay.csv";
    if (out) {
      std::filesystem::create_directories(*out);
      csv = *out / "replay.csv";
    }
    t.recording()->writeCsv(csv.string());
    std::cout << "replay of " << *replay << " (" << a.counters().trials
              << " trials learned): " << toString(t.status()) << " after "
              << double(t.steps()) * task.dt << " s, return " << total << ", chest height "
              << t.observation().chestHeight << " m; trajectory " << csv.string() << "\n";
    if (perturbedEpisodes > 0) {
      const aegsbfn::EvalResult r = perturbedEvaluation(a);
      std::cout << "perturbed starts: " << r.successes << " of " << r.episodes << " stood\n";
    }
    return t.success() ? 0 : 3;
  }

  /// The stop rule (run.stop_when_kept, common/settling_run.hpp).
  [[nodiscard]] bool learningDone() const noexcept { return settlingRun.kept(); }

  template <class Agent>
  void afterTrial(Agent& a, StandUpTask& t, const aegsbfn::TrialStats& s,
                  const std::optional<std::filesystem::path>& out) {
    const std::uint64_t trial = s.trial + 1;
    const bool first = s.success.value_or(false) && !firstSuccess;
    if (first) firstSuccess = trial;
    if (out) {
      if (trialsCsv) {
        const auto w = a.actorNetwork().weightMatrix();
        writeTrialRow(trial, t, w.size() > 0 ? double(w.cwiseAbs().maxCoeff()) : 0.0);
      }
      const bool every = trajectoryEvery > 0 && trial % std::uint64_t(trajectoryEvery) == 0;
      const bool last = std::int64_t(trial) == run.trials || settlingRun.mayStopAfter(trial);
      if (first || every || last || trial == 1)
        t.recording()->writeCsv((*out / trajectoryName(trial)).string());
    }
    settlingRun.afterTrial(a, t, s, run.seed, [&](std::uint64_t trial, std::int64_t n) {
      return checkStarts(a, trial, n);
    });
  }

  /// --inspect: see addFlags. The standing state s* is the last state of
  /// the greedy trial of the first checkpoint whose greedy trial stands (of
  /// the last checkpoint when none does). "Near s*": a_i(s*) >= a_min, the
  /// allocation test's own reach. "Dwell": the units whose activation trace
  /// xi (eq. 13, eta and xi_max of agent.*) passes xi_max during the greedy
  /// trial while older than T_erase, i.e. the units AE-GSBFN's eq. 12 would
  /// eliminate in that trial.
  template <class Agent>
  int inspectCheckpoints(Agent& a, StandUpTask& t,
                         const std::optional<std::filesystem::path>& out) {
    struct Pass {
      std::vector<StandUpTask::State> states;
      StandUpOutcome outcome;
      double longestStanding;
    };
    std::vector<Pass> passes;
    for (const std::string& file : inspect) {
      aegsbfn::io::loadAgentCheckpoint(file, a);
      Pass p;
      p.states = aegsbfn::examples::runEpisode(t, run.seed, [&](const auto& s) {
                   return a.greedyAction(s);
                 }).states;
      p.outcome = t.outcome();
      p.longestStanding = double(t.trialStats().longestStanding) * task.dt;
      passes.push_back(std::move(p));
    }
    std::size_t ref = passes.size() - 1;
    for (std::size_t k = 0; k < passes.size(); ++k)
      if (passes[k].outcome == StandUpOutcome::Stood) {
        ref = k;
        break;
      }
    const StandUpTask::State stand = passes[ref].states.back();
    const StandUpTask::State start = passes[ref].states.front();  // deterministic
    const double logAMin = std::log(agent.growth.allocation.aMin);
    const auto tEraseSteps =
        std::int64_t(std::floor(agent.growth.tErase / task.dt * (1.0 + 1e-12)));
    std::string csv =
        "checkpoint,trials,greedy_outcome,greedy_seconds,greedy_longest_standing_s,actor_units,"
        "critic_units,actor_near_stand,critic_near_stand,value_stand,noise_scale_stand,u_hip_stand,"
        "u_knee_stand,u_ankle_stand,value_start,actor_weight_max,actor_eliminated,"
        "actor_eliminated_near_stand,actor_eliminated_near_start,critic_eliminated,"
        "critic_eliminated_near_stand,critic_eliminated_near_start,"
        "actor_dwell_units,critic_dwell_units\n";
    std::map<std::uint64_t, Eigen::VectorXd> prevActor, prevCritic;
    for (std::size_t k = 0; k < passes.size(); ++k) {
      aegsbfn::io::loadAgentCheckpoint(inspect[k], a);
      auto near = [&](const auto& net, const Eigen::VectorXd& c, const StandUpTask::State& at) {
        const Eigen::VectorXd z = net.shape().matrix() * (at - c);
        return -0.5 * z.squaredNorm() >= logAMin;
      };
      auto census = [&](const auto& net, std::map<std::uint64_t, Eigen::VectorXd>& prev,
                        int& nearNow, int& gone, int& goneNear, int& goneNearStart) {
        std::map<std::uint64_t, Eigen::VectorXd> now;
        nearNow = gone = goneNear = goneNearStart = 0;
        for (Index i = 0; i < net.units(); ++i) {
          now[net.unitId(i)] = net.centre(i);
          nearNow += near(net, now[net.unitId(i)], stand) ? 1 : 0;
        }
        for (const auto& [id, c] : prev)
          if (!now.count(id)) {
            ++gone;
            goneNear += near(net, c, stand) ? 1 : 0;
            goneNearStart += near(net, c, start) ? 1 : 0;
          }
        prev = std::move(now);
      };
      auto dwell = [&](const auto& net) {
        auto ws = net.makeWorkspace();
        Eigen::VectorXd xi = Eigen::VectorXd::Zero(net.units());
        std::vector<bool> hit(std::size_t(net.units()), false);
        int count = 0;
        for (std::size_t step = 0; step < passes[k].states.size(); ++step) {
          net.evaluate(passes[k].states[step], ws);
          xi = agent.growth.eta * xi + ws.activations().template cast<double>();
          for (Index i = 0; i < net.units(); ++i)
            if (!hit[std::size_t(i)] && xi[i] > agent.growth.xiMax &&
                net.unitAgeSteps()[i] + std::int64_t(step) > tEraseSteps) {
              hit[std::size_t(i)] = true;
              ++count;
            }
        }
        return count;
      };
      int actorNear = 0, actorGone = 0, actorGoneNear = 0, actorGoneStart = 0;
      int criticNear = 0, criticGone = 0, criticGoneNear = 0, criticGoneStart = 0;
      census(a.actorNetwork(), prevActor, actorNear, actorGone, actorGoneNear, actorGoneStart);
      census(a.criticNetwork(), prevCritic, criticNear, criticGone, criticGoneNear,
             criticGoneStart);
      const double vStand = double(a.value(stand));
      const auto u = a.greedyAction(stand);
      const double vStart = double(a.value(passes[k].states.front()));
      const auto w = a.actorNetwork().weightMatrix();
      char buf[1024];
      std::snprintf(buf, sizeof buf,
                    "%s,%llu,%s,%.2f,%.2f,%lld,%lld,%d,%d,%.4g,%.3g,%.4g,%.4g,%.4g,%.4g,%.4g,%d,%d,"
                    "%d,%d,%d,%d,%d,%d\n",
                    std::filesystem::path(inspect[k]).filename().string().c_str(),
                    static_cast<unsigned long long>(a.counters().trials),
                    toString(passes[k].outcome), double(passes[k].states.size()) * task.dt,
                    passes[k].longestStanding, static_cast<long long>(a.actorNetwork().units()),
                    static_cast<long long>(a.criticNetwork().units()), actorNear, criticNear,
                    vStand, a.noise().scale(vStand), u[0] / task.uMax, u[1] / task.uMax,
                    u[2] / task.uMax, vStart, w.size() > 0 ? double(w.cwiseAbs().maxCoeff()) : 0.0,
                    actorGone, actorGoneNear, actorGoneStart, criticGone, criticGoneNear,
                    criticGoneStart, dwell(a.actorNetwork()), dwell(a.criticNetwork()));
      csv += buf;
    }
    std::cout << "standing state s* (end of the greedy trial of " << inspect[ref] << "):";
    for (Index d = 0; d < stand.size(); ++d) std::cout << ' ' << stand[d];
    std::cout << "\n" << csv;
    if (out) {
      std::filesystem::create_directories(*out);
      aegsbfn::examples::writeTextAtomically(*out / "inspect.csv", csv);
    }
    return 0;
  }

  /// Greedy episodes from perturbedEpisodes perturbed starts: start k is
  /// drawn from RandomStream(seed, kPerturbedStream).split(k), the same for
  /// every checkpoint of a seed; each start is a fresh task (its settled
  /// seated state differs).
  template <class Agent>
  aegsbfn::EvalResult perturbedEvaluation(Agent& a) const {
    constexpr std::uint64_t kPerturbedStream = 0x70657274;  // "pert"
    return greedyFromPerturbedStarts(a, aegsbfn::RandomStream(run.seed, kPerturbedStream),
                                     perturbedEpisodes);
  }

  /// The perturbed starts of the settling's greedy check after learning
  /// trial `trial` (noise.settle_check_starts): n starts drawn from
  /// RandomStream(seed, kCheckStream).split(trial), a stream apart from the
  /// perturbed evaluation's, so the evaluation's starts are not the ones the
  /// settling was gated on, and every check draws new ones.
  template <class Agent>
  aegsbfn::EvalResult checkStarts(Agent& a, std::uint64_t trial, std::int64_t n) const {
    constexpr std::uint64_t kCheckStream = 0x63686B73;  // "chks"
    return greedyFromPerturbedStarts(a, aegsbfn::RandomStream(run.seed, kCheckStream).split(trial),
                                     n);
  }

  /// n greedy episodes, episode k from the perturbed start drawn from
  /// root.split(k) (perturbedStart, task.perturb_* ranges).
  template <class Agent>
  aegsbfn::EvalResult greedyFromPerturbedStarts(Agent& a, const aegsbfn::RandomStream& root,
                                                std::int64_t n) const {
    aegsbfn::EvalResult r;
    r.episodes = n;
    double sum = 0.0, length = 0.0;
    for (std::int64_t k = 0; k < n; ++k) {
      aegsbfn::RandomStream rng = root.split(std::uint64_t(k));
      StandUpTask t(
          aegsbfn::examples::perturbedStart(task, perturbation, rng, targetLower, targetUpper));
      const aegsbfn::EvalResult e = aegsbfn::evaluateGreedy(a, t, 1, run.seed);
      r.returns.push_back(e.meanReturn);
      r.lengths.push_back(e.lengths.front());
      r.succeeded.push_back(e.successes == 1);
      r.successes += e.successes;
      sum += e.meanReturn;
      length += e.meanLength;
    }
    if (n > 0) {
      r.meanReturn = sum / double(n);
      r.meanLength = length / double(n);
    }
    return r;
  }

  template <class Agent>
  void addEvaluation(JsonObject& j, Agent& a) const {
    const aegsbfn::EvalResult r = perturbedEvaluation(a);
    j.add("perturbed_eval_episodes", static_cast<long long>(r.episodes))
        .add("perturbed_eval_successes", static_cast<long long>(r.successes))
        .add("perturbed_eval_success_rate", r.successRate())
        .add("perturbed_eval_mean_return", r.meanReturn);
  }

  void writeTrialRow(std::uint64_t trial, const StandUpTask& t, double weightMax) {
    const aegsbfn::examples::StandUpTrialStats d = t.trialStats();  // by value: derived per call
    const double dt = task.dt;
    auto seconds = [dt](std::int64_t steps) { return double(steps) * dt; };
    char buf[512];
    std::snprintf(buf, sizeof buf, "%llu,%s,%lld,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.6g",
                  static_cast<unsigned long long>(trial), toString(t.outcome()),
                  static_cast<long long>(t.steps()), d.maxChestHeight,
                  d.seatLeftStep < 0 ? -1.0 : seconds(d.seatLeftStep), seconds(d.offSeatSteps),
                  seconds(d.longestStanding), d.maxTrunkPitch, d.minTrunkPitch,
                  t.observation().chestHeight, t.observation().trunkPitch, d.meanAbsAction,
                  weightMax);
    trialsCsv->append(buf);
  }

  // The run's counters at a checkpoint, restored by --resume (the task's own
  // count only the trials of this invocation).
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
  std::uint64_t clipsBefore = 0, clampsBefore = 0;

  void addSummary(JsonObject& j, const StandUpTask& t) const {
    j.add("action_clips", static_cast<unsigned long long>(clipsBefore + t.actionClips()))
        .add("target_clamps", static_cast<unsigned long long>(clampsBefore + t.targetClamps()))
        .add("noise", noise.v1 > noise.v0 ? "low-pass Gaussian, value-scaled" : "low-pass Gaussian")
        .add("noise_trial_scale", settlingRun.scale());
  }
};

}  // namespace

int main(int argc, char** argv) {
  return aegsbfn::examples::runLearningProgram<StandUpProgram>(argc, argv);
}
