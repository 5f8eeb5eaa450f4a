// examples/common/learning_program.hpp - the front end every learning
// program of the project shares: one command line, one YAML config, one set
// of run outputs, generic over the task and the agent.
//
// A program describes itself with a Setup type:
//   struct Setup {
//     using TaskType = ...;                    // an aegsbfn::Task
//     using Noise = ...;                       // a NoisePolicy
//     static constexpr int StateDim = ..., ActionDim = ...;
//     static constexpr const char* program = "aegsbfn-x", *summary = "...";
//     AgentConfig agent;                       // defaults for this task
//     RunConfig run;                           // default trials, eval episodes
//     aegsbfn::PolicyParams<Noise> noise;      // the noise's parameters (the agent
//                                              // builds it with agent.dt)
//     void checkNoise() const;                 // optional: more noise.* checks
//     void declare(ParameterTable&);           // its task.* and noise.* keys
//     TaskType makeTask();                     // validates the task params
//     // optional hooks, used when present:
//     void addFlags(CLI::App&);                // extra flags (e.g. --replay)
//     void applyFlags(ParameterTable&);        // after the config: flags that set keys
//     std::optional<int> beforeTraining(Agent&, TaskType&,
//         const std::optional<std::filesystem::path>& out);  // e.g. a replay
//         // instead of training: a value is the exit status, nothing is trained
//     void afterTrial(Agent&, TaskType&, const TrialStats&,
//         const std::optional<std::filesystem::path>& out);  // e.g. trajectories
//     bool learningDone() const;               // a stop rule (e.g. run.stop_when_kept):
//         // true after a trial ends learning there; asked after every trial and
//         // once before training (a resumed run that had stopped learns no more)
//     void addSummary(JsonObject&, const TaskType&);        // extra summary keys
//     void addEvaluation(JsonObject&, Agent&);               // extra evaluation after learning
//     std::vector<std::string> modelFiles() const;          // files of the run identity
//     void addRunCounters(std::vector<std::pair<std::string, std::uint64_t>>&,
//                         const TaskType&) const;           // summary counters so far,
//     void restoreRunCounters(const std::map<std::string, std::uint64_t>&);  // kept in
//                                                           // checkpoints, restored on resume
//     static constexpr EvalRanking evalRanking = ...;      // what ranks evaluations of the
//                                                           // same success rate (the best one)
//     using Variants = std::tuple<...>;  int variant() const;  // other builds of the program
//         // (other task types or dimensions) that the config selects: when the parsed
//         // config makes variant() k >= 0 (-1: this build), the command line is parsed
//         // again with the k-th of Variants, a Setup declaring the same keys, and it runs
//   };
// and main() is `return runLearningProgram<Setup>(argc, argv);`.
//
// Flags: --seed, --trials, --growth ae|a|none, --config FILE.yaml, --out DIR,
// --progress, --eval N, --eval-every N, --checkpoint-every N, --resume FILE, --extend-trials,
// --help (which lists every config key with its current default). Flags
// override the config file; their numbers are read by the config's parser
// (number_parse.hpp). Everything (flags, the config file, the task's, the
// agent's and the noise's parameters, the trial length, the resume checks)
// is validated before anything is written into --out; a bad flag, config,
// --out or --resume exits with status 2 and a message, an error during the
// run with status 1. The run folder is locked (run_lock.hpp) from its first
// check until the process exits.
//
// Outputs in --out: config.yaml (the resolved parameters: rerunning with
// `--config config.yaml` repeats the run), run-identity.txt (run_identity.hpp;
// also in every checkpoint's info block), monitor.csv (one row per trial),
// summary.json (at the end; see runWith below for the fields),
// checkpoints/checkpoint-<trial>.aegc (aegsbfn::io agent checkpoints: every
// --checkpoint-every trials and after the last trial; the newest 5 are kept).
// With --eval-every N: evaluations.csv (a greedy evaluation, evaluate.hpp,
// every N trials; kEvaluationsHeader) and checkpoints/checkpoint-best.aegc,
// the agent of the best evaluation so far (betterEvaluation, by the Setup's
// evalRanking), beside the numbered ones and never pruned. Evaluating reads
// the actor only, so the learning rows are the same with or without it.
// --resume FILE --out DIR continues the run in DIR from the checkpoint FILE
// (parameters from DIR/config.yaml unless --config is given): a checkpoint
// of another run, parameters other than the run's, or a --trials below the
// checkpoint's trial (or other than run.trials without --extend-trials) is
// refused, naming each difference; else monitor.csv is cut back to the
// checkpoint's trial (a torn last row dropped) and appended to, the Setup's
// summary counters are restored from the checkpoint, and the run goes on
// until run.trials trials in all, repeating exactly the rows and the summary
// an uninterrupted run writes (except the wall-clock fields).
// Seeds: the agent's stream is RandomStream(seed); trial k starts from
// train()'s reset stream for (seed, k); greedy evaluation episode k from
// RandomStream(seed, kEvalStream).split(k), so evaluation never replays a
// training start.
//
// Thread safety: runs on the main thread.
#pragma once

#include <cerrno>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/io/checkpoint_directory.hpp"
#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/io/monitor_writer.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/evaluate.hpp"
#include "aegsbfn/learning/train.hpp"
#include "common/number_parse.hpp"
#include "common/parameter_table.hpp"
#include "common/progress_display.hpp"
#include "common/run_identity.hpp"
#include "common/run_lock.hpp"
#include "common/run_outputs.hpp"
#include "common/startup_note.hpp"

namespace aegsbfn::examples {

// Greedy evaluation (aegsbfn/learning/evaluate.hpp): the stream id of its
// resets, its statistics and the episode runner.
using aegsbfn::EvalResult;
using aegsbfn::evaluateGreedy;
using aegsbfn::kEvalStream;

/// Bad flags or config: exit status 2, nothing written.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The learner's parameters, as the config's agent.* keys: the library's own
/// parameter structs (each default is theirs), every key bound to a member.
/// agent.dt is the one control period of the agent, its growth and its noise
/// (the agent hands it to them); agent.u_max is the one action bound (a task
/// that also bounds its input takes it from here).
struct AgentConfig {
  ActorCriticParams learner;             ///< eqs. 1-7: critic, actor, dt
  AeGsbfnGrowth::Params growth;          ///< eqs. 10-13 (--growth a: the allocation only)
  std::vector<double> actorShape{1.0};   ///< diagonal of the actor's M (eq. 9)
  std::vector<double> criticShape{1.0};  ///< diagonal of the critic's M (eq. 9)
  GaussianSoftmaxNetworkParams network;  ///< each network's unit cap (agent.max_units)
  std::vector<double> gridLower{0.0};    ///< --growth none: fixed grid of units
  std::vector<double> gridUpper{1.0};
  std::vector<double> gridCounts{5.0};

  void declare(ParameterTable& t) {
    TdLambdaParams& critic = learner.critic;
    GullapalliParams& actor = learner.actor;
    t.add("agent.gamma", &critic.gamma, "discount factor per control step (eq. 2)");
    t.add("agent.alpha", &actor.alpha, "actor learning rate (eq. 4)");
    t.add("agent.beta", &critic.beta, "critic learning rate (eq. 5)");
    t.add("agent.lambda", &critic.lambda, "eligibility-trace decay (eq. 6)");
    t.add("agent.actor_lambda", &actor.lambda,
          "actor eligibility trace: decay gamma * actor_lambda per step (0: none, the paper's "
          "eq. 4; not in the paper)");
    t.add("agent.actor_weight_bound", &actor.weightBound,
          "bound B on the actor's weights: each update clips them to [-B, B], so the pre-squash "
          "output stays within B (0: none, the paper's eq. 4; not in the paper)");
    t.add("agent.dt", &learner.dt,
          "control period in s (eq. 7), of the agent, its growth and its noise");
    t.add("agent.u_max", &actor.uMax,
          "action bound u_max per action dimension, or one for all (eq. 1)");
    t.add("agent.actor_shape", &actorShape, "diagonal of the actor's shape matrix M (eq. 9)");
    t.add("agent.critic_shape", &criticShape, "diagonal of the critic's shape matrix M (eq. 9)");
    t.add("agent.delta_max", &growth.allocation.deltaMax,
          "allocation: |h(t)| threshold delta_max (eq. 10)");
    t.add("agent.a_min", &growth.allocation.aMin,
          "allocation: activation threshold a_min (eq. 10)");
    t.add("agent.t_add", &growth.tAdd,
          "AE: no allocation for T_add s after an elimination (eq. 11)");
    t.add("agent.eta", &growth.eta, "AE: decay eta of the activation trace xi (eq. 13)");
    t.add("agent.xi_max", &growth.xiMax, "AE: activation-trace threshold xi_max (eq. 12)");
    t.add("agent.t_erase", &growth.tErase,
          "AE: minimum unit age T_erase in s before elimination (eq. 12)");
    t.add("agent.max_units", &network.maxUnits,
          "cap on the units of each network (an allocation beyond it is refused and counted)");
    t.add("agent.grid_lower", &gridLower, "--growth none: lower corner of the fixed grid of units");
    t.add("agent.grid_upper", &gridUpper, "--growth none: upper corner of the fixed grid of units");
    t.add("agent.grid_counts", &gridCounts, "--growth none: grid points per state dimension");
    t.atLeast("agent.max_units", 1);
  }
};

/// Binds a task's control period and action bound to the agent's, their
/// one owner: dt = agent.dt, uMax = agent.u_max (within which eq. 1 keeps
/// every action; the task's clip guards its input with the same value).
/// Throws std::invalid_argument unless agent.u_max is one value; `bounds`
/// says what it bounds (for the message).
inline void bindToAgent(const AgentConfig& agent, double& dt, double& uMax,
                        const std::string& bounds) {
  const std::vector<double>& u = agent.learner.actor.uMax;
  if (u.size() != 1)
    throw std::invalid_argument("agent.u_max must be one value, " + bounds + "; got " +
                                std::to_string(u.size()));
  dt = agent.learner.dt;
  uMax = u[0];
}

/// The run's settings, as the config's run.* keys (and the flags).
struct RunConfig {
  std::uint64_t seed = 1;
  std::int64_t trials = 100;
  std::string growth = "ae";
  std::int64_t evalEpisodes = 10;

  void declare(ParameterTable& t) {
    t.add("run.seed", &seed, "root seed of every random stream (--seed)");
    t.add("run.trials", &trials, "learning trials (--trials)");
    t.add("run.growth", &growth, "growth policy of both networks (--growth)", {"ae", "a", "none"});
    t.add("run.eval", &evalEpisodes, "greedy evaluation episodes after learning (--eval)");
    t.atLeast("run.trials", 0);
    t.atLeast("run.eval", 0);
  }
};

template <class Setup, class AG, class CG>
using AgentFor =
    ActorCritic<Setup::StateDim, Setup::ActionDim, AG, CG, typename Setup::Noise, double>;

namespace detail {

inline Eigen::VectorXd toVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
}

template <class Net>
Net makeNetwork(const std::vector<double>& shape, const AgentConfig& c, const char* which) {
  try {
    return Net(Net::Shape::diagonal(toVector(shape)), Net::OutDimAtCompileTime, c.network);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("agent.") + which + "_shape: " + e.what());
  }
}

/// The parameters of growth policy Growth from agent.*.
template <class Growth>
PolicyParams<Growth> growthParams(const AgentConfig& c) {
  if constexpr (std::is_same_v<Growth, AeGsbfnGrowth>)
    return c.growth;
  else if constexpr (std::is_same_v<Growth, AGsbfnGrowth>)
    return AGsbfnGrowth::Params{c.growth.allocation};
  else
    return {};
}

template <class Net>
void placeFixedGrid(Net& net, const AgentConfig& c) {
  std::vector<Index> counts;
  for (double v : c.gridCounts) {
    if (!(v >= 1.0 && v == std::floor(v)))
      throw UsageError("agent.grid_counts: every entry must be a whole number >= 1, got " +
                       std::to_string(v));
    counts.push_back(Index(v));
  }
  try {
    const Eigen::VectorXd lower = toVector(c.gridLower), upper = toVector(c.gridUpper);
    placeGrid(net, Eigen::Ref<const Eigen::VectorXd>(lower),
              Eigen::Ref<const Eigen::VectorXd>(upper), counts);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("agent.grid_*: ") + e.what());
  }
}

}  // namespace detail

/// Builds the agent; every parameter problem becomes a UsageError.
template <class Setup, class AG, class CG>
AgentFor<Setup, AG, CG> makeAgent(const Setup& setup, const AgentConfig& c, std::uint64_t seed) {
  using Agent = AgentFor<Setup, AG, CG>;
  if (!(c.learner.actor.lambda >= 0.0 && c.learner.actor.lambda <= 1.0))  // named by its key
    throw UsageError("agent.actor_lambda must be in [0, 1], got " +
                     std::to_string(c.learner.actor.lambda));
  if (!(std::isfinite(c.learner.actor.weightBound) && c.learner.actor.weightBound >= 0.0))
    throw UsageError("agent.actor_weight_bound must be finite and >= 0 (0: no bound), got " +
                     std::to_string(c.learner.actor.weightBound));
  auto actorNet = detail::makeNetwork<typename Agent::ActorNetwork>(c.actorShape, c, "actor");
  auto criticNet = detail::makeNetwork<typename Agent::CriticNetwork>(c.criticShape, c, "critic");
  if constexpr (std::is_same_v<AG, NoGrowth>) {
    detail::placeFixedGrid(actorNet, c);
    detail::placeFixedGrid(criticNet, c);
  }
  try {
    if constexpr (requires { setup.checkNoise(); }) setup.checkNoise();
    return Agent(c.learner, std::move(actorNet), std::move(criticNet), detail::growthParams<AG>(c),
                 detail::growthParams<CG>(c), setup.noise, RandomStream(seed));
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("agent/noise parameters: ") + e.what());
  }
}

/// Checkpoint and resume settings (--checkpoint-every, --resume).
struct CheckpointConfig {
  std::int64_t every = 0;             ///< trials between checkpoints (0: only the last)
  std::optional<std::string> resume;  ///< checkpoint file to continue from
  bool extendTrials = false;          ///< --extend-trials: a resume may change run.trials
  /// --eval-every: trials between greedy evaluations during learning (0: none),
  /// each of max(1, run.eval) episodes, into evaluations.csv; the best one's
  /// agent is kept as checkpoints/checkpoint-best.aegc.
  std::int64_t evalEvery = 0;
};

/// Header of evaluations.csv (--eval-every; the columns of Stable-Baselines3's
/// EvalCallback log: timesteps = learning steps so far, the mean and
/// population standard deviation of the episode returns, the mean episode
/// length in steps, the success rate; then the trial and episode count, and
/// best = 1 on the rows that replaced checkpoint-best.aegc).
inline constexpr const char* kEvaluationsHeader =
    "timesteps,trial,mean_reward,std_reward,mean_ep_length,success_rate,episodes,best";

/// What ranks two evaluations of the same success rate (a Setup may name
/// one: `static constexpr EvalRanking evalRanking = ...;`).
enum class EvalRanking {
  Return,  ///< the higher mean return (the default)
  /// The longer mean episode, then the higher mean return: for a task whose
  /// episodes end early only on a failure and whose running reward is a
  /// cost (the stamping's), where the higher return is the earlier fall.
  Length,
};

/// One evaluation's figures for the ranking.
struct EvalScore {
  double rate = -1.0;  ///< success rate (NaN counts as 0)
  double meanReturn = -std::numeric_limits<double>::infinity();
  double meanLength = -1.0;  ///< control steps
};

/// The better of two evaluations: the higher success rate, then by
/// `ranking` (Stable-Baselines3 keeps the best mean reward; a success rate
/// first, because a task's success is what its controller is for).
inline bool betterEvaluation(const EvalScore& e, const EvalScore& best,
                             EvalRanking ranking = EvalRanking::Return) {
  const double r = std::isnan(e.rate) ? 0.0 : e.rate;
  if (r != best.rate) return r > best.rate;
  if (ranking == EvalRanking::Length && e.meanLength != best.meanLength)
    return e.meanLength > best.meanLength;
  return e.meanReturn > best.meanReturn;
}

/// Fraction of successes among the last n entries (NaN when empty).
inline double successRateOfLast(const std::vector<bool>& history, std::size_t n) {
  if (history.empty()) return std::nan("");
  const std::size_t k = std::min(n, history.size());
  std::size_t ok = 0;
  for (std::size_t i = history.size() - k; i < history.size(); ++i) ok += history[i] ? 1 : 0;
  return double(ok) / double(k);
}

/// Most steps one trial may have: the trial length is checked against it
/// before the task (and its per-trial buffers) is built.
inline constexpr double kMaxStepsPerTrial = 1e6;

/// Refuses task.max_steps or task.trial_seconds / agent.dt above
/// kMaxStepsPerTrial, naming the parameter (other values are the task's to check).
inline void checkTrialLength(const ParameterTable& table, double agentDt) {
  auto number = [](double v) {  // whole numbers in digits, not "1e+12"
    return v == std::floor(v) && std::abs(v) < 1e18 ? std::to_string(static_cast<long long>(v))
                                                    : io::formatNumber(v);
  };
  if (const auto* e = table.find("task.trial_seconds"); e && agentDt > 0.0) {
    if (const auto* const* seconds = std::get_if<double*>(&e->target)) {
      const double steps = **seconds / agentDt;
      if (**seconds > 0.0 && !(steps <= kMaxStepsPerTrial))
        throw UsageError("task.trial_seconds = " + number(**seconds) + " s is " + number(steps) +
                         " steps of agent.dt = " + number(agentDt) + " s; a trial has at most " +
                         number(kMaxStepsPerTrial) + " steps (task.trial_seconds <= " +
                         number(kMaxStepsPerTrial * agentDt) + " s at this agent.dt)");
    }
  }
  if (const auto* e = table.find("task.max_steps")) {
    double steps = 0.0;
    std::visit(
        [&](auto* p) {
          if constexpr (std::is_arithmetic_v<std::remove_pointer_t<decltype(p)>>)
            steps = double(*p);
        },
        e->target);
    if (steps > kMaxStepsPerTrial)
      throw UsageError("task.max_steps = " + number(steps) + "; a trial has at most " +
                       number(kMaxStepsPerTrial) + " steps");
  }
}

namespace detail {

/// The task, from the Setup's task.* parameters (a bad one is a UsageError).
template <class Setup>
typename Setup::TaskType buildTask(Setup& setup) {
  StartupNote note(Setup::program, "building the task (task.*)");
  try {
    return setup.makeTask();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("task parameters: ") + e.what());
  }
}

/// Refuses run.* and flag values that no run can have.
inline void checkRunSettings(const RunConfig& run, const std::optional<std::string>& outDir,
                             const CheckpointConfig& ckpt) {
  if (run.trials < 0)
    throw UsageError("run.trials must be >= 0, got " + std::to_string(run.trials));
  if (run.evalEpisodes < 0)
    throw UsageError("run.eval must be >= 0, got " + std::to_string(run.evalEpisodes));
  if (ckpt.every < 0)
    throw UsageError("--checkpoint-every must be >= 0, got " + std::to_string(ckpt.every));
  if (ckpt.resume && !outDir)
    throw UsageError("--resume needs --out, the folder of the run to continue");
  if (ckpt.extendTrials && !ckpt.resume)
    throw UsageError(
        "--extend-trials needs --resume (it changes run.trials of a run it continues)");
}

/// The task's name (its name() when it has one, else the program's).
template <class Setup>
std::string taskNameOf(typename Setup::TaskType& task) {
  if constexpr (requires { task.name(); })
    return std::string(task.name());
  else
    return std::string(Setup::program);
}

/// The run identity: the config, the model files, --eval-every and the
/// Setup's own flags that shape the outputs.
template <class Setup>
RunIdentity programIdentity(Setup& setup, const ParameterTable& table, const std::string& taskName,
                            const CheckpointConfig& ckpt) {
  std::vector<std::string> modelFiles;
  if constexpr (requires { setup.modelFiles(); }) modelFiles = setup.modelFiles();
  try {
    RunIdentity id = makeRunIdentity(Setup::program, taskName, table, modelFiles);
    // A flag rather than a config key, but it shapes evaluations.csv and
    // the best checkpoint: a resume must keep it.
    id.entries.emplace_back("eval_every", std::to_string(ckpt.evalEvery));
    return id;
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

/// A task that may refuse an action holding a NaN or an infinity and end
/// the trial on it reports so with nonFiniteAction(); the runner counts
/// those trials (summary.json's non_finite_action_trials).
template <class T>
inline constexpr bool kReportsNonFiniteAction = requires(const T& t) {
  { t.nonFiniteAction() } -> std::convertible_to<bool>;
};

/// The run counters the runner itself keeps (across resumes, in checkpoints).
struct RunnerCounters {
  std::uint64_t nonFiniteActionTrials = 0;  ///< trials ended by a refused non-finite action
};

/// The summary counters so far (kept in checkpoints): the runner's, then the Setup's.
template <class Setup>
std::vector<std::pair<std::string, std::uint64_t>> runCountersOf(Setup& setup,
                                                                 typename Setup::TaskType& task,
                                                                 const RunnerCounters& own) {
  std::vector<std::pair<std::string, std::uint64_t>> c;
  if constexpr (kReportsNonFiniteAction<typename Setup::TaskType>)
    c.emplace_back("non_finite_action_trials", own.nonFiniteActionTrials);
  if constexpr (requires { setup.addRunCounters(c, task); }) setup.addRunCounters(c, task);
  return c;
}

/// Checks the --out folder (created if missing), locks it into `lock` and
/// makes sure files can be created in it; a new run needs a folder without
/// a run, a resume one with a run. Returns the folder.
inline std::filesystem::path openRunFolder(const std::string& outDir, const CheckpointConfig& ckpt,
                                           std::optional<RunFolderLock>& lock) {
  if (outDir.empty()) throw UsageError("--out: the folder name is empty");
  const std::filesystem::path out = outDir;
  std::error_code ec;
  const bool exists = std::filesystem::exists(out, ec);
  if (ec) throw UsageError("--out " + out.string() + ": " + ec.message());
  if (exists && !std::filesystem::is_directory(out, ec))
    throw UsageError("--out " + out.string() + " exists and is not a folder");
  if (!exists && ckpt.resume)
    throw UsageError("--resume: --out " + out.string() + " does not exist");
  if (!exists && !std::filesystem::create_directories(out, ec) && ec)
    throw UsageError("--out " + out.string() + ": cannot create the folder: " + ec.message());
  try {
    lock.emplace(out);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--out ") + e.what());
  }
  if (::access(out.c_str(), W_OK) != 0)
    throw UsageError("--out " + out.string() + ": the folder is not writable");
  // access() says yes to root where no file can be made (/proc, a
  // read-only mount): create and remove a probe file.
  {
    const std::filesystem::path probe =
        out / (".aegsbfn-write-probe-" + std::to_string(::getpid()));
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (f == nullptr)
      throw UsageError("--out " + out.string() +
                       ": cannot create files in the folder: " + std::strerror(errno));
    std::fclose(f);
    std::filesystem::remove(probe, ec);
  }
  if (ckpt.resume) {
    for (const char* f : {"monitor.csv", "config.yaml", kRunIdentityFile})
      if (!std::filesystem::exists(out / f, ec))
        throw UsageError("--resume: --out " + out.string() + " holds no " + f +
                         " (not a run folder of this version)");
  } else {
    for (const char* f : {"monitor.csv", "summary.json", "config.yaml", kRunIdentityFile})
      if (std::filesystem::exists(out / f, ec))
        throw UsageError("--out " + out.string() + " already holds a run (" + f +
                         "); choose a new folder");
  }
  return out;
}

/// --resume: loads the checkpoint into the agent and refuses it (naming
/// every difference) unless the checkpoint, the folder `out` and this
/// invocation are one run; then restores the summary counters (the
/// runner's into `own`, the Setup's by its restoreRunCounters).
template <class Setup, class Agent>
void resumeRun(Setup& setup, Agent& agent, typename Setup::TaskType& task,
               const std::filesystem::path& out, const RunIdentity& identity, const RunConfig& run,
               const CheckpointConfig& ckpt, RunnerCounters& own) {
  std::optional<StartupNote> note(std::in_place, Setup::program,
                                  "reading the checkpoint " + *ckpt.resume);
  CheckpointRunInfo info;
  try {
    const std::vector<std::uint8_t> bytes = io::readFileBytes(*ckpt.resume);
    io::decodeAgentCheckpoint(bytes, *ckpt.resume, agent);
    info = readCheckpointRunInfo(bytes, *ckpt.resume);
  } catch (const std::exception& e) {
    throw UsageError("--resume " + *ckpt.resume + ": " + e.what());
  }
  note.reset();
  const std::filesystem::path idFile = out / kRunIdentityFile;
  const RunIdentity folder = [&] {
    try {
      return readRunIdentity(idFile);
    } catch (const std::runtime_error& e) {
      throw UsageError(std::string("--resume: ") + e.what());
    }
  }();
  if (info.identity.entries.empty())
    throw UsageError("--resume " + *ckpt.resume +
                     ": the checkpoint holds no run identity, so it cannot be matched to " +
                     idFile.string());
  std::string problems;
  auto report = [&](const std::vector<std::string>& lines, const std::string& what) {
    if (lines.empty()) return;
    problems += "\n" + what + ":";
    for (const auto& l : lines) problems += "\n" + l;
  };
  report(identityDifferences(info.identity, "the checkpoint", folder, idFile.string()),
         "--resume " + *ckpt.resume + " is a checkpoint of another run than " + out.string());
  report(identityDifferences(identity, "this invocation", folder, idFile.string()),
         "this invocation's parameters differ from the run in " + out.string() +
             " (--resume without --config reads " + (out / "config.yaml").string() + ")");
  const std::uint64_t done = agent.counters().trials;
  if (std::uint64_t(run.trials) < done)
    problems += "\nrun.trials (--trials) = " + std::to_string(run.trials) +
                " is below the checkpoint's trial " + std::to_string(done) +
                "; a resume cannot undo trials";
  else if (identity.value(kTrialsKey) != folder.value(kTrialsKey) && !ckpt.extendTrials)
    problems += "\nrun.trials (--trials) = " + std::to_string(run.trials) + ", the run in " +
                out.string() + " has " + folder.value(kTrialsKey).value_or("nothing") +
                "; pass --extend-trials to change the length of the run";
  for (const auto& [name, value] : runCountersOf(setup, task, own))
    if (!info.counters.contains(name))
      problems += "\nthe checkpoint holds no counter." + name + " for summary.json";
  std::optional<io::MonitorLog> keptLog;
  try {
    keptLog = io::readMonitor(out / "monitor.csv", io::MonitorTail::DropTorn);
  } catch (const std::runtime_error& e) {
    problems += std::string("\n") + e.what();
  }
  if (keptLog) {
    std::erase_if(keptLog->rows, [&](const io::MonitorRow& r) { return r.trial > done; });
    bool inOrder = keptLog->rows.size() == done;
    for (std::size_t k = 0; inOrder && k < keptLog->rows.size(); ++k)
      inOrder = keptLog->rows[k].trial == k + 1;
    if (!inOrder)
      problems += "\n" + (out / "monitor.csv").string() + " holds " +
                  std::to_string(keptLog->rows.size()) + " rows up to trial " +
                  std::to_string(done) + ", expected trials 1 to " + std::to_string(done);
  }
  if (!problems.empty()) throw UsageError("--resume refused (nothing changed):" + problems);
  if constexpr (kReportsNonFiniteAction<typename Setup::TaskType>)
    own.nonFiniteActionTrials = info.counters.at("non_finite_action_trials");
  if constexpr (requires { setup.restoreRunCounters(info.counters); })
    setup.restoreRunCounters(info.counters);
}

/// The successes of the run's trials (for the summary).
struct SuccessTally {
  std::vector<bool> history;  ///< success of every trial of the run
  std::optional<std::uint64_t> first;
  std::int64_t successes = 0;

  /// @param trial the trial's number, from 1.
  void add(bool ok, std::uint64_t trial) {
    history.push_back(ok);
    if (!ok) return;
    ++successes;
    if (!first) first = trial;
  }
};

/// evaluations.csv (--eval-every; kEvaluationsHeader) and the best evaluation so far.
struct EvaluationLog {
  std::string text = std::string(kEvaluationsHeader) + "\n";
  EvalRanking ranking = EvalRanking::Return;
  EvalScore best;
  std::optional<std::uint64_t> bestTrial;
  std::int64_t count = 0;

  /// The rows of an earlier log up to trial `done` (a resume).
  void keepRows(const std::filesystem::path& file, std::uint64_t done) {
    std::ifstream lines(file);
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line)) {
      std::vector<std::string> f;
      std::istringstream cells(line);
      for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
      if (f.size() != 8 || std::stoull(f[1]) > done) continue;
      text += line + "\n";
      ++count;
      if (f[7] == "1") {
        best = {std::stod(f[5]), std::stod(f[2]), std::stod(f[4])};
        bestTrial = std::stoull(f[1]);
      }
    }
  }

  /// Adds the evaluation after `trial` (`steps` learning steps); returns
  /// whether it is the best so far.
  bool add(const EvalResult& e, std::uint64_t steps, std::uint64_t trial) {
    const EvalScore score{e.successRate(), e.meanReturn, e.meanLength};
    const bool better = betterEvaluation(score, best, ranking);
    if (better) {
      best = score;
      bestTrial = trial;
    }
    ++count;
    text += std::to_string(steps) + "," + std::to_string(trial) + "," +
            io::formatNumber(e.meanReturn) + "," + io::formatNumber(e.stdReturn) + "," +
            io::formatNumber(e.meanLength) + "," + io::formatNumber(e.successRate()) + "," +
            std::to_string(e.episodes) + "," + (better ? "1" : "0") + "\n";
    return better;
  }
};

/// The monitor.csv row of a trial.
inline io::MonitorRow monitorRow(const TrialStats& s, bool ok, double t) {
  io::MonitorRow row;
  row.r = s.trialReturn;
  row.l = s.length;
  row.t = t;
  row.trial = s.trial + 1;
  row.success = ok;
  row.actorUnits = s.actorUnits;
  row.criticUnits = s.criticUnits;
  row.allocations = s.allocations;
  row.eliminations = s.eliminations;
  return row;
}

/// summary.json's fields (see the file comment), the Setup's own added.
template <class Setup, class Agent>
JsonObject runSummary(Setup& setup, Agent& agent, typename Setup::TaskType& task,
                      const std::string& taskName, const RunConfig& run, const SuccessTally& tally,
                      const EvaluationLog& evaluations, const EvalResult& eval,
                      const RunnerCounters& own, double wall,
                      std::optional<unsigned long long> stoppedAt) {
  JsonObject summary;
  summary.add("program", Setup::program)
      .add("task", taskName)
      .add("growth", run.growth)
      .add("seed", static_cast<unsigned long long>(run.seed))
      .add("trials", static_cast<long long>(agent.counters().trials))
      .add("stopped_at_trial", stoppedAt)
      .add("steps", static_cast<unsigned long long>(agent.counters().steps))
      .add("first_success_trial",
           tally.first ? std::optional<unsigned long long>(*tally.first) : std::nullopt)
      .add("successes", static_cast<long long>(tally.successes))
      .add("success_rate_last_100", successRateOfLast(tally.history, 100))
      .add("eval_episodes", static_cast<long long>(eval.episodes))
      .add("eval_mean_return", eval.meanReturn)
      .add("eval_std_return", eval.stdReturn)
      .add("eval_successes", static_cast<long long>(eval.successes))
      .add("eval_success_rate", eval.successRate())
      .add("eval_mean_length", eval.meanLength)
      .add("evaluations", static_cast<long long>(evaluations.count))
      .add("best_eval_trial", evaluations.bestTrial
                                  ? std::optional<unsigned long long>(*evaluations.bestTrial)
                                  : std::nullopt)
      .add("best_eval_success_rate", evaluations.bestTrial ? evaluations.best.rate : std::nan(""))
      .add("actor_units", static_cast<long long>(agent.actorNetwork().units()))
      .add("critic_units", static_cast<long long>(agent.criticNetwork().units()))
      .add("actor_allocations",
           static_cast<unsigned long long>(agent.actorGrowth().counters().allocations))
      .add("actor_eliminations",
           static_cast<unsigned long long>(agent.actorGrowth().counters().eliminations))
      .add("critic_allocations",
           static_cast<unsigned long long>(agent.criticGrowth().counters().allocations))
      .add("critic_eliminations",
           static_cast<unsigned long long>(agent.criticGrowth().counters().eliminations))
      .add("actor_refused_allocations",
           static_cast<unsigned long long>(agent.actorNetwork().refusedAllocations()))
      .add("critic_refused_allocations",
           static_cast<unsigned long long>(agent.criticNetwork().refusedAllocations()))
      .add("skipped_updates", static_cast<unsigned long long>(agent.counters().skippedUpdates));
  if constexpr (kReportsNonFiniteAction<typename Setup::TaskType>)
    summary.add("non_finite_action_trials",
                static_cast<unsigned long long>(own.nonFiniteActionTrials));
  summary.add("wall_seconds", wall);
  if constexpr (requires { setup.addSummary(summary, task); }) setup.addSummary(summary, task);
  if constexpr (requires { setup.addEvaluation(summary, agent); })
    setup.addEvaluation(summary, agent);  // e.g. perturbed-start evaluation
  return summary;
}

/// One run with growth policies AG (actor) and CG (critic): validation,
/// the run folder, an optional resume, training with its per-trial outputs,
/// the final evaluation and the summary.
template <class Setup, class AG, class CG>
int runWith(Setup& setup, const ParameterTable& table, const RunConfig& run,
            const std::optional<std::string>& outDir, bool progress, const CheckpointConfig& ckpt) {
  using Agent = AgentFor<Setup, AG, CG>;
  // Validation: everything is built and checked before anything is written.
  checkTrialLength(table, setup.agent.learner.dt);
  typename Setup::TaskType task = buildTask(setup);
  std::optional<StartupNote> note(std::in_place, Setup::program,
                                  "building the agent (agent.*, noise.*)");
  Agent agent = makeAgent<Setup, AG, CG>(setup, setup.agent, run.seed);
  note.reset();
  checkRunSettings(run, outDir, ckpt);
  const std::string taskName = taskNameOf<Setup>(task);
  const RunIdentity identity = programIdentity(setup, table, taskName, ckpt);

  // The run folder: checked and locked before anything is written into it.
  std::filesystem::path out;
  std::optional<RunFolderLock> lock;
  if (outDir) out = openRunFolder(*outDir, ckpt, lock);
  RunnerCounters own;
  if (ckpt.resume) resumeRun(setup, agent, task, out, identity, run, ckpt, own);
  if constexpr (requires {
                  setup.beforeTraining(agent, task, std::optional<std::filesystem::path>{});
                }) {
    const std::optional<int> status = setup.beforeTraining(
        agent, task, outDir ? std::optional<std::filesystem::path>(out) : std::nullopt);
    if (status) return *status;
  }

  // Outputs.
  std::optional<io::MonitorWriter> monitor;
  SuccessTally tally;
  const std::uint64_t done = agent.counters().trials;
  if (outDir && ckpt.resume) {
    const io::MonitorLog kept = io::truncateMonitor(out / "monitor.csv", done);
    for (const io::MonitorRow& r : kept.rows) tally.add(r.success, r.trial);
    monitor.emplace(io::MonitorWriter::append(out / "monitor.csv", kept.tStart));
    if (ckpt.extendTrials) {  // the run's new length, in both records of the folder
      writeTextAtomically(out / "config.yaml", table.toYaml());
      writeTextAtomically(out / kRunIdentityFile, identity.text());
    }
  } else if (outDir) {
    writeTextAtomically(out / "config.yaml", table.toYaml());
    writeTextAtomically(out / kRunIdentityFile, identity.text());
    monitor.emplace(out / "monitor.csv", taskName);
  }
  std::optional<io::CheckpointDirectory> checkpoints;
  if (outDir) checkpoints.emplace(out / "checkpoints");
  // --eval-every: evaluations.csv (rewritten whole after each evaluation; on
  // --resume cut back to the checkpoint's trial) and the best evaluation.
  EvaluationLog evaluations;
  if constexpr (requires { Setup::evalRanking; }) evaluations.ranking = Setup::evalRanking;
  if (outDir && ckpt.evalEvery > 0 && ckpt.resume &&
      std::filesystem::exists(out / "evaluations.csv"))
    evaluations.keepRows(out / "evaluations.csv", done);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto checkpointBytes = [&] {
    return withRunIdentity(io::encodeAgentCheckpoint(agent, elapsed()), identity,
                           runCountersOf(setup, task, own));
  };

  ProgressDisplay display(std::int64_t(agent.counters().trials), run.trials, progress);
  auto saveCheckpoint = [&] {
    if (checkpoints) checkpoints->save(agent.counters().trials, checkpointBytes());
  };
  auto evaluateNow = [&](std::uint64_t trial) {
    const EvalResult e =
        evaluateGreedy(agent, task, std::max<std::int64_t>(1, run.evalEpisodes), run.seed);
    if (evaluations.add(e, agent.counters().steps, trial) && checkpoints)
      checkpoints->saveBest(checkpointBytes());
    if (outDir) writeTextAtomically(out / "evaluations.csv", evaluations.text);
  };
  auto learningDone = [&] {
    if constexpr (requires { setup.learningDone(); })
      return bool(setup.learningDone());
    else
      return false;
  };
  auto onTrial = [&](const TrialStats& s) {
    const bool ok = s.success.value_or(false);
    tally.add(ok, s.trial + 1);
    if constexpr (kReportsNonFiniteAction<typename Setup::TaskType>)
      if (task.nonFiniteAction()) ++own.nonFiniteActionTrials;
    if (monitor) monitor->write(monitorRow(s, ok, monitor->elapsed()));
    if constexpr (requires {
                    setup.afterTrial(agent, task, s, std::optional<std::filesystem::path>{});
                  })
      setup.afterTrial(agent, task, s,
                       outDir ? std::optional<std::filesystem::path>(out) : std::nullopt);
    if (ckpt.every > 0 && (s.trial + 1) % std::uint64_t(ckpt.every) == 0 &&
        std::int64_t(s.trial + 1) < run.trials)
      saveCheckpoint();
    if (ckpt.evalEvery > 0 && (s.trial + 1) % std::uint64_t(ckpt.evalEvery) == 0)
      evaluateNow(s.trial + 1);
    display.update(std::int64_t(s.trial), s.trialReturn, ok, s.actorUnits, s.criticUnits,
                   elapsed());
    return !learningDone();  // false: train() ends after this trial
  };
  TrainOptions options;
  options.trials = learningDone() ? 0 : std::max<std::int64_t>(0, run.trials - std::int64_t(done));
  options.seed = run.seed;
  train(agent, task, options, onTrial);
  saveCheckpoint();
  const EvalResult eval = evaluateGreedy(agent, task, run.evalEpisodes, run.seed);
  const double wall = elapsed();

  const std::uint64_t learned = agent.counters().trials;
  const std::optional<unsigned long long> stoppedAt =
      learningDone() && std::int64_t(learned) < run.trials
          ? std::optional<unsigned long long>(learned)
          : std::nullopt;
  const JsonObject summary =
      runSummary(setup, agent, task, taskName, run, tally, evaluations, eval, own, wall, stoppedAt);
  if (outDir) writeTextAtomically(out / "summary.json", summary.text());
  std::cout << summary.text();
  return 0;
}

}  // namespace detail

/// Parses the command line and the config, validates, trains, evaluates and
/// writes the outputs. Returns the process exit status (0, 1 run error, 2 usage).
template <class Setup>
int runLearningProgram(int argc, char** argv, Setup setup = {});

namespace detail {

/// Runs the k-th Setup of Variants (a Setup's variants, see the file comment).
template <class Variants, std::size_t... K>
int runVariant(int k, int argc, char** argv, std::index_sequence<K...>) {
  static_assert((!requires { typename std::tuple_element_t<K, Variants>::Variants; } && ...),
                "a Setup's variant must not have variants of its own");
  int status = -1;
  ((k == int(K) ? (status = runLearningProgram<std::tuple_element_t<K, Variants>>(argc, argv)) : 0),
   ...);
  if (status < 0) throw std::logic_error("Setup::variant() is past its Variants");
  return status;
}

}  // namespace detail

template <class Setup>
int runLearningProgram(int argc, char** argv, Setup setup) {
  try {
    ParameterTable table;
    RunConfig& run = setup.run;
    run.declare(table);
    setup.agent.declare(table);
    setup.declare(table);

    CLI::App app(Setup::summary, Setup::program);
    // Numbers are taken as text and read by the config's parser (the same
    // range checks and messages as in a YAML file).
    std::optional<std::string> seed, trials, evalEpisodes, every, evalEvery;
    std::optional<std::string> growth, configPath, outDir;
    bool progress = false;
    CheckpointConfig ckpt;
    app.add_option("--seed", seed, "root seed of every random stream (run.seed)");
    app.add_option("--trials", trials, "number of learning trials (run.trials)");
    app.add_option("--growth", growth,
                   "growth policy of both networks (run.growth): ae = AE-GSBFN (allocation and "
                   "elimination), a = A-GSBFN (allocation only), none = a fixed grid of units")
        ->check(CLI::IsMember({"ae", "a", "none"}));
    app.add_option("--config", configPath,
                   "YAML file setting any of the parameters listed below; unknown keys and bad "
                   "values are errors; flags override it")
        ->check(CLI::ExistingFile);
    app.add_option("--out", outDir,
                   "folder for config.yaml, monitor.csv and summary.json (created; must not "
                   "hold an earlier run); without it nothing is written but the summary on stdout");
    app.add_flag("--progress", progress,
                 "show trial, return, success rate, units, trials/s and ETA on stderr (one live "
                 "line on a terminal, plain lines otherwise)");
    app.add_option("--eval", evalEpisodes,
                   "greedy evaluation episodes after learning (run.eval), from their own seeds");
    app.add_option("--checkpoint-every", every,
                   "save an agent checkpoint into OUT/checkpoints every N trials (0: only after "
                   "the last trial; the newest 5 are kept)");
    app.add_option("--eval-every", evalEvery,
                   "greedy evaluation every N trials during learning (max(1, run.eval) episodes "
                   "each) into OUT/evaluations.csv; the best one's agent is kept as "
                   "OUT/checkpoints/checkpoint-best.aegc (0: none)");
    app.add_option("--resume", ckpt.resume,
                   "continue the run in --out from this checkpoint of it; without --config the "
                   "parameters are read from OUT/config.yaml; any difference from the run's "
                   "(OUT/run-identity.txt) is refused; --trials counts the whole run; "
                   "'latest': the newest numbered checkpoint in OUT/checkpoints that validates")
        ->check(CLI::IsMember({"latest"}) | CLI::ExistingFile);
    app.add_flag("--extend-trials", ckpt.extendTrials,
                 "with --resume: allow a --trials other than the run's (not below the "
                 "checkpoint's trial); config.yaml and run-identity.txt get the new value");
    if constexpr (requires { setup.addFlags(app); }) setup.addFlags(app);
    app.footer("Config keys (YAML sections agent, run, task, noise) with their defaults:\n" +
               table.describe());
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    }
    try {
      if (configPath) {
        table.load(*configPath);
      } else if (ckpt.resume && outDir && !outDir->empty() &&
                 std::filesystem::is_regular_file(std::filesystem::path(*outDir) / "config.yaml")) {
        table.load((std::filesystem::path(*outDir) / "config.yaml").string());
      }
      if (seed) table.setFromText("run.seed", *seed, "--seed");
      if (trials) table.setFromText("run.trials", *trials, "--trials");
      if (evalEpisodes) table.setFromText("run.eval", *evalEpisodes, "--eval");
      // The program's own flags that set config keys (through the same parser).
      if constexpr (requires { setup.applyFlags(table); }) setup.applyFlags(table);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
    if (every) {
      std::string why;
      const auto n = parseWholeNumber<std::int64_t>(*every, 0, INT64_MAX, why);
      if (!n) throw UsageError("--checkpoint-every: " + why);
      ckpt.every = *n;
    }
    if (evalEvery) {
      std::string why;
      const auto n = parseWholeNumber<std::int64_t>(*evalEvery, 0, INT64_MAX, why);
      if (!n) throw UsageError("--eval-every: " + why);
      ckpt.evalEvery = *n;
    }
    if (growth) run.growth = *growth;
    if (run.growth != "ae" && run.growth != "a" && run.growth != "none")
      throw UsageError("run.growth must be ae, a or none, got " + run.growth);
    // Dimensions are compile-time: a config that asks for another state or
    // action space runs one of the Setup's variants, which parses the same input.
    if constexpr (requires { typename Setup::Variants; }) {
      using Variants = typename Setup::Variants;
      const int k = setup.variant();
      if (k >= 0)
        return detail::runVariant<Variants>(
            k, argc, argv, std::make_index_sequence<std::tuple_size_v<Variants>>{});
    }
    if (ckpt.resume && *ckpt.resume == "latest") {
      if (!outDir || outDir->empty())
        throw UsageError("--resume latest needs --out, the run folder whose checkpoints it reads");
      const std::filesystem::path dir = std::filesystem::path(*outDir) / "checkpoints";
      std::vector<std::string> rejected;
      const auto found =
          io::findLatestValidCheckpoint(dir, io::validateCheckpointContainer, &rejected);
      if (!found) {
        std::string why = "--resume latest: no numbered checkpoint in " + dir.string();
        why += rejected.empty() ? "" : " validates:";
        for (const std::string& r : rejected) why += "\n  " + r;
        throw UsageError(why);
      }
      for (const std::string& r : rejected)
        std::cerr << Setup::program << ": --resume latest: skipped " << r << "\n";
      ckpt.resume = found->string();
    }

    if (run.growth == "ae")
      return detail::runWith<Setup, AeGsbfnGrowth, AeGsbfnGrowth>(setup, table, run, outDir,
                                                                  progress, ckpt);
    if (run.growth == "a")
      return detail::runWith<Setup, AGsbfnGrowth, AGsbfnGrowth>(setup, table, run, outDir, progress,
                                                                ckpt);
    return detail::runWith<Setup, NoGrowth, NoGrowth>(setup, table, run, outDir, progress, ckpt);
  } catch (const UsageError& e) {
    std::cerr << Setup::program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << Setup::program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace aegsbfn::examples
