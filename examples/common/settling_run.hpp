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
//     checkpoint's trials; a killed run's later lines are dropped.
// Either way the resumed run sets the same noise scale and repeats the
// uninterrupted run's trials.
//
// The stop rule (run.stop_when_kept K, ours, not the paper's; the count is
// SuccessSettling::successesInARow, success_settling.hpp): with greedy
// gating, learning ends after the trial whose greedy episode is the K-th
// success in a row (kept()). The count is rebuilt with the rest of the
// settling's state from settle-greedy.csv on a resume.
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
  /// run.stop_when_kept: learning ends once this many greedy episodes in a
  /// row succeeded (0: the run learns its run.trials).
  std::int64_t stopWhenKept = 0;

  void declare(ParameterTable& t) {
    t.add("noise.settle_floor", &settle.floor,
          "success settling: noise factor when every trial of the window succeeded, in [0, 1] "
          "(1: off; not in the paper)");
    t.add("noise.settle_window", &settle.window,
          "success settling: outcomes (trials, or greedy episodes) the success rate is taken over");
    t.add("noise.settle_greedy_every", &greedyEvery,
          "success settling: 0 counts the learning trials' successes; N counts a greedy "
          "episode's after every N trials");
    t.add("run.stop_when_kept", &stopWhenKept,
          "end learning once this many greedy settling episodes in a row succeeded (0: learn "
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
    if (stopWhenKept > 0 && (greedyEvery == 0 || !enabled()))
      throw std::invalid_argument(
          "run.stop_when_kept = " + std::to_string(stopWhenKept) +
          " counts the greedy settling episodes: it needs noise.settle_greedy_every > 0 and "
          "noise.settle_floor < 1 (or run.stop_when_kept: 0)");
    (void)SuccessSettling(settle);
  }

  [[nodiscard]] bool enabled() const noexcept { return settle.floor < 1.0; }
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
    settling_.emplace(config.settle);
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
  /// greedy episode when that trial is a multiple of greedy_every (seed:
  /// the run's, for evaluateGreedy) and logs it; sets the noise scale.
  template <class Agent, Task T>
  void afterTrial(Agent& agent, T& task, const TrialStats& stats, std::uint64_t seed) {
    if (!settling_) return;
    const std::uint64_t trial = stats.trial + 1;
    if (config_.greedyEvery == 0) {
      settling_->record(stats.success.value_or(false));
      agent.noise().setTrialScale(settling_->scale());
    } else if (const std::optional<bool> ok = settleOnGreedyEpisode(*settling_, agent, task, trial,
                                                                    config_.greedyEvery, seed)) {
      if (log_) {
        *log_ << trial << ',' << (*ok ? 1 : 0) << std::endl;
        if (!*log_) throw std::runtime_error(std::string("cannot write ") + kLogFile);
      }
    }
  }

  /// The noise's trial scale m now (1 when off).
  [[nodiscard]] double scale() const noexcept { return settling_ ? settling_->scale() : 1.0; }
  [[nodiscard]] bool enabled() const noexcept { return settling_.has_value(); }
  /// Greedy episodes in a row that succeeded, up to the last one run.
  [[nodiscard]] std::int64_t keptEpisodes() const noexcept {
    return settling_ ? std::int64_t(settling_->successesInARow()) : 0;
  }
  /// The stop rule holds: run.stop_when_kept > 0 greedy episodes in a row succeeded.
  [[nodiscard]] bool kept() const noexcept {
    return settling_ && settling_->keptFor(config_.stopWhenKept);
  }
  /// Learning trial `trial` (from 1, not yet passed to afterTrial) may be the
  /// run's last: its greedy episode, if it succeeds, makes kept() true. For
  /// the logs a program writes after the last trial.
  [[nodiscard]] bool mayStopAfter(std::uint64_t trial) const noexcept {
    return settling_ && config_.stopWhenKept > 0 && config_.greedyEvery > 0 &&
           trial % std::uint64_t(config_.greedyEvery) == 0 &&
           keptEpisodes() + 1 >= config_.stopWhenKept;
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
