// examples/common/settling_run.hpp - a learning program's success settling
// (aegsbfn/learning/success_settling.hpp; ours, not the paper's) over a
// whole run: its noise.settle_* keys, its log settle-greedy.csv in --out,
// and its state rebuilt on --resume.
//
// The settling's state is the outcomes of its last `window` trials or
// greedy episodes, so a resumed run records them again in order:
//   - settle_greedy_every 0 (the learning trials' outcomes): the success
//     column of monitor.csv, up to the checkpoint's trial;
//   - settle_greedy_every N: settle-greedy.csv, one line "trial,succeeded"
//     (1 or 0) per greedy episode, cut back (atomically) to the lines of the
//     checkpoint's trials; a killed run's later lines are dropped. With
//     noise.settle_check_starts C each check writes 1 + C lines, the
//     learning start's episode first, all with the check's trial.
// Either way the resumed run sets the same noise scale and repeats the
// uninterrupted run's trials.
//
// Perturbed check starts (noise.settle_check_starts C, ours): each greedy
// check is the episode from the learning start followed by C episodes from
// perturbed starts that the program draws for that check (the
// perturbedStarts callable of afterTrial), each one outcome of the
// settling (settleOnGreedyCheck); noise.settle_window counts checks, the
// settling's window is that many checks' outcomes.
//
// The stop rule (run.stop_when_kept K, ours, not the paper's; the count is
// SuccessSettling::successesInARow, success_settling.hpp): with greedy
// gating, learning ends after the trial whose greedy check is the K-th in a
// row all of whose episodes succeeded (kept()). The count is rebuilt with
// the rest of the settling's state from settle-greedy.csv on a resume.
//
// A program holds one SettlingRun, calls begin() in beforeTraining (after
// a resume has restored the agent) and afterTrial() after each learning
// trial; its agent's noise must have setTrialScale (ValueScaledLowPassNoise).
//
// Thread safety: one thread per object.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/learning/success_settling.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/learning/train.hpp"
#include "common/number_parse.hpp"
#include "common/parameter_table.hpp"
#include "common/run_outputs.hpp"

namespace aegsbfn::examples {

/// The values of the noise.settle_* keys.
struct SettlingConfig {
  SuccessSettling::Params settle;  ///< floor 1 (the library's default): off, the paper's method
  /// 0: the settling counts the learning trials' successes; N: it counts a
  /// greedy episode's after every N trials (logged in settle-greedy.csv).
  std::int64_t greedyEvery = 0;
  /// run.stop_when_kept: learning ends once this many greedy checks in a
  /// row succeeded (0: the run learns its run.trials).
  std::int64_t stopWhenKept = 0;
  /// noise.settle_check_starts: greedy episodes from perturbed starts, drawn
  /// anew for each check by the program, that join the greedy episode from
  /// the learning start in every check (0: that episode alone). Each
  /// episode is one outcome of the settling; the window and the stop rule
  /// count whole checks.
  std::int64_t checkStarts = 0;

  /// Declares the noise.settle_* keys and run.stop_when_kept; with
  /// perturbedCheckStarts (a program that draws perturbed starts and passes
  /// them to SettlingRun::afterTrial) noise.settle_check_starts too.
  void declare(ParameterTable& t, bool perturbedCheckStarts = false) {
    t.add("noise.settle_floor", &settle.floor,
          "success settling: noise factor when every trial of the window succeeded, in [0, 1] "
          "(1: off; not in the paper)");
    t.add("noise.settle_window", &settle.window,
          "success settling: learning trials, or greedy checks, the success rate is taken over");
    t.add("noise.settle_greedy_every", &greedyEvery,
          "success settling: 0 counts the learning trials' successes; N counts a greedy "
          "check's after every N trials");
    if (perturbedCheckStarts) {
      t.add("noise.settle_check_starts", &checkStarts,
            "success settling: greedy episodes from perturbed starts (drawn anew each time) that "
            "join each greedy check's episode from the learning start (0: none)");
      t.atLeast("noise.settle_check_starts", 0);
    }
    t.add("run.stop_when_kept", &stopWhenKept,
          "end learning once this many greedy settling checks in a row succeeded (0: learn "
          "run.trials; needs noise.settle_greedy_every > 0; not in the paper)");
    t.atLeast("noise.settle_greedy_every", 0);
    t.atLeast("run.stop_when_kept", 0);
  }

  /// Throws std::invalid_argument listing the settling's problems.
  void validate() const {
    if (greedyEvery < 0)
      throw std::invalid_argument("noise.settle_greedy_every must be >= 0, got " +
                                  std::to_string(greedyEvery));
    if (stopWhenKept < 0)
      throw std::invalid_argument("run.stop_when_kept must be >= 0 (0: never stop early), got " +
                                  std::to_string(stopWhenKept));
    if (checkStarts < 0)
      throw std::invalid_argument("noise.settle_check_starts must be >= 0, got " +
                                  std::to_string(checkStarts));
    if (checkStarts > 0 && greedyEvery == 0)
      throw std::invalid_argument(
          "noise.settle_check_starts = " + std::to_string(checkStarts) +
          " joins the greedy settling checks: it needs "
          "noise.settle_greedy_every > 0 (or noise.settle_check_starts: 0)");
    if (stopWhenKept > 0 && (greedyEvery == 0 || !enabled()))
      throw std::invalid_argument(
          "run.stop_when_kept = " + std::to_string(stopWhenKept) +
          " counts the greedy settling checks: it needs noise.settle_greedy_every > 0 and "
          "noise.settle_floor < 1 (or run.stop_when_kept: 0)");
    (void)SuccessSettling(settle);
  }

  [[nodiscard]] bool enabled() const noexcept { return settle.floor < 1.0; }
  /// Outcomes one greedy check records: its episode from the learning start
  /// and checkStarts more.
  [[nodiscard]] std::int64_t checkEpisodes() const noexcept { return 1 + checkStarts; }
  /// The SuccessSettling of the settling: its window counts outcomes, so a
  /// window of W checks is W checkEpisodes() outcomes.
  [[nodiscard]] SuccessSettling::Params outcomeParams() const noexcept {
    SuccessSettling::Params p = settle;
    if (greedyEvery > 0) p.window = settle.window * Index(checkEpisodes());
    return p;
  }
};

class SettlingRun {
 public:
  /// The log of greedy-gated settling, in the run folder.
  static constexpr const char* kLogFile = "settle-greedy.csv";

  /// Starts the run's settling (nothing when config is off): on a resume
  /// (agent.counters().trials > 0 with an out folder) records the finished
  /// outcomes again and sets the agent's noise scale; opens the log.
  /// Throws std::invalid_argument on a bad config, std::runtime_error when
  /// a file cannot be read or written.
  template <class Agent>
  void begin(const SettlingConfig& config, Agent& agent,
             const std::optional<std::filesystem::path>& out) {
    config.validate();
    config_ = config;
    settling_.reset();
    if (!config.enabled()) return;
    settling_.emplace(config.outcomeParams());
    const std::uint64_t done = agent.counters().trials;
    if (done > 0 && out) {
      if (config.greedyEvery == 0)
        replayMonitor(*out / "monitor.csv", done);
      else
        replayLog(*out / kLogFile, done);
      agent.noise().setTrialScale(settling_->scale());
    }
    if (config.greedyEvery > 0 && out) {
      std::filesystem::create_directories(*out);
      log_.emplace(*out / kLogFile, std::ios::app);
      if (!*log_) throw std::runtime_error("cannot write " + (*out / kLogFile).string());
    }
  }

  /// After learning trial stats.trial + 1: records its outcome, or runs the
  /// greedy check when that trial is a multiple of greedy_every and logs it
  /// (one line per episode); sets the noise scale. The check is one greedy
  /// episode on task (seed: the run's, for evaluateGreedy) followed, with
  /// noise.settle_check_starts C > 0, by perturbedStarts(trial, C): the
  /// EvalResult of C greedy episodes from perturbed starts that the program
  /// draws for this check.
  template <class Agent, Task T, class PerturbedStarts>
  void afterTrial(Agent& agent, T& task, const TrialStats& stats, std::uint64_t seed,
                  PerturbedStarts&& perturbedStarts) {
    if (!settling_) return;
    const std::uint64_t trial = stats.trial + 1;
    if (config_.greedyEvery == 0) {
      settling_->record(stats.success.value_or(false));
      agent.noise().setTrialScale(settling_->scale());
      return;
    }
    const std::optional<EvalResult> r =
        settleOnGreedyCheck(*settling_, agent, trial, config_.greedyEvery, [&] {
          EvalResult check = evaluateGreedy(agent, task, 1, seed);
          if (config_.checkStarts > 0) {
            const EvalResult more = perturbedStarts(trial, config_.checkStarts);
            if (more.succeeded.size() != std::size_t(config_.checkStarts))
              throw std::logic_error("SettlingRun: the check's perturbed starts returned " +
                                     std::to_string(more.succeeded.size()) +
                                     " outcomes, expected " + std::to_string(config_.checkStarts));
            // the whole check's episodes, in order (means are not used here)
            check.returns.insert(check.returns.end(), more.returns.begin(), more.returns.end());
            check.lengths.insert(check.lengths.end(), more.lengths.begin(), more.lengths.end());
            check.succeeded.insert(check.succeeded.end(), more.succeeded.begin(),
                                   more.succeeded.end());
            check.successes += more.successes;
            check.episodes += more.episodes;
          }
          return check;
        });
    if (r && log_) {
      for (const bool ok : r->succeeded) *log_ << trial << ',' << (ok ? 1 : 0) << '\n';
      log_->flush();
      if (!*log_) throw std::runtime_error(std::string("cannot write ") + kLogFile);
    }
  }

  /// afterTrial for a program without perturbed check starts
  /// (noise.settle_check_starts must be 0).
  template <class Agent, Task T>
  void afterTrial(Agent& agent, T& task, const TrialStats& stats, std::uint64_t seed) {
    afterTrial(agent, task, stats, seed, [](std::uint64_t, std::int64_t) -> EvalResult {
      throw std::logic_error(
          "SettlingRun: noise.settle_check_starts > 0 needs a program that "
          "draws perturbed starts");
    });
  }

  /// The noise's trial scale m now (1 when off).
  [[nodiscard]] double scale() const noexcept { return settling_ ? settling_->scale() : 1.0; }
  [[nodiscard]] bool enabled() const noexcept { return settling_.has_value(); }
  /// Greedy checks in a row all of whose episodes succeeded, up to the last one run.
  [[nodiscard]] std::int64_t keptChecks() const noexcept {
    return settling_ ? std::int64_t(settling_->successesInARow()) / config_.checkEpisodes() : 0;
  }
  /// The stop rule holds: run.stop_when_kept > 0 greedy checks in a row succeeded.
  [[nodiscard]] bool kept() const noexcept {
    return settling_ && settling_->keptFor(config_.stopWhenKept * config_.checkEpisodes());
  }
  /// Learning trial `trial` (from 1, not yet passed to afterTrial) may be the
  /// run's last: its greedy episode, if it succeeds, makes kept() true. For
  /// the logs a program writes after the last trial.
  [[nodiscard]] bool mayStopAfter(std::uint64_t trial) const noexcept {
    return settling_ && config_.stopWhenKept > 0 && config_.greedyEvery > 0 &&
           trial % std::uint64_t(config_.greedyEvery) == 0 &&
           keptChecks() + 1 >= config_.stopWhenKept;
  }

 private:
  void replayMonitor(const std::filesystem::path& file, std::uint64_t done) {
    const io::MonitorLog log =
        io::readMonitor(file, io::MonitorTail::DropTorn);  // a torn last row: dropped
    for (const io::MonitorRow& r : log.rows)
      if (r.trial <= done) settling_->record(r.success);
  }

  void replayLog(const std::filesystem::path& file, std::uint64_t done) {
    std::ifstream in(file);
    std::string kept;
    std::uint64_t line = 0;
    for (std::string row; std::getline(in, row);) {
      ++line;
      if (row.empty()) continue;
      const std::size_t comma = row.find(',');
      const std::string flag = comma == std::string::npos ? "" : row.substr(comma + 1);
      std::string why;
      const std::optional<std::uint64_t> trial =
          parseWholeNumber<std::uint64_t>(std::string_view(row).substr(0, comma), 0,
                                          std::numeric_limits<std::uint64_t>::max(), why);
      if (trial && *trial > done) break;  // after the checkpoint: cut
      if (!trial || (flag != "0" && flag != "1")) {
        if (in.peek() == std::char_traits<char>::eof()) break;  // a line torn by a kill
        throw std::runtime_error(file.string() + ":" + std::to_string(line) +
                                 ": expected \"trial,0|1\", got '" + row + "'");
      }
      settling_->record(flag == "1");
      kept += row + '\n';
    }
    in.close();
    writeTextAtomically(file, kept);  // a kill during the cut leaves the old file or the new one
  }

  SettlingConfig config_;
  std::optional<SuccessSettling> settling_;
  std::optional<std::ofstream> log_;
};

}  // namespace aegsbfn::examples
