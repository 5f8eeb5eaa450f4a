// run_folder.hpp - RunFolder, one learning run (one method, one seed) read
// back from its folder: monitor.csv (one row per trial), summary.json when
// present, and the trajectory CSVs beside them. No paper equation; this is
// the input of the aggregation and the figures of the stand-up experiment
// (docs/reproducing.md, the paper's Figs. 7 and 9-11).
//
// monitor.csv: a '#' line holding a JSON object (Stable-Baselines3 Monitor
// header; "env_id" names the task), then a header with at least the columns
// r (return), l (length, steps), success (0 or 1), actor_units and
// critic_units; trial is used when present (else the row number). Other
// columns are ignored. summary.json, when present, gives growth, seed and
// task; without it the method is the parent folder's name, the seed the
// digits of the folder's name and the task the monitor's env_id (or the
// grand-parent folder). So runs made one per job on a cluster can be read
// from the folders alone, finished or not.
//
// summary.json's stopped_at_trial (a whole number, the last trial learned)
// marks a run that the stop rule run.stop_when_kept ended before its
// run.trials: the learner is frozen from that trial on, so the tools count
// its last row for every later trial. Absent (older folders) or null (the
// run went its full length) it is empty; a value that is not a whole number
// >= 0, or is not the last trial of monitor.csv, is an error naming
// summary.json.
//
// Thread safety: plain data; the functions are reentrant.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "csv_table.hpp"
#include "json_value.hpp"

namespace aegsbfn::tools {

struct RunFolder {
  std::filesystem::path path;
  std::string task;    ///< e.g. "standup"
  std::string method;  ///< growth key: "ae", "a", "none", or the parent folder's name
  std::optional<long> seed;
  std::vector<long> trial;  ///< trial numbers, from 1, increasing
  std::vector<double> ret;  ///< return of each trial
  std::vector<double> length;
  std::vector<int> success;  ///< 0/1 per trial
  std::vector<double> actorUnits;
  std::vector<double> criticUnits;
  bool hasSummary = false;
  std::optional<long> summaryFirstSuccess;  ///< first_success_trial of summary.json
  std::optional<double> evalMeanReturn;
  std::optional<long> evalEpisodes, evalSuccesses;            ///< the final greedy evaluation's
  std::optional<long> perturbedEpisodes, perturbedSuccesses;  ///< perturbed-start evaluation's
  /// best_eval_success_rate: the success rate of the best greedy evaluation
  /// during learning (--eval-every; absent or null without one).
  std::optional<double> bestEvalSuccessRate;
  /// stopped_at_trial of summary.json: the last trial learned when the stop
  /// rule run.stop_when_kept ended the run early (then the last of `trial`);
  /// empty when absent or null.
  std::optional<long> stoppedAtTrial;
  std::vector<std::filesystem::path> trajectories;  ///< trajectory*.csv, replay*.csv, sorted

  /// First trial with success == 1, from monitor.csv.
  [[nodiscard]] std::optional<long> firstSuccessTrial() const {
    for (std::size_t i = 0; i < success.size(); ++i)
      if (success[i] == 1) return trial[i];
    return std::nullopt;
  }
  /// Whether trial number t succeeded (false when it is not in the monitor).
  [[nodiscard]] bool trialSucceeded(long t) const {
    for (std::size_t i = 0; i < trial.size(); ++i)
      if (trial[i] == t) return success[i] == 1;
    return false;
  }
};

/// The label of a method in tables and legends.
[[nodiscard]] inline std::string methodLabel(const std::string& method) {
  if (method == "ae") return "AE-GSBFN";
  if (method == "a") return "A-GSBFN";
  if (method == "none") return "fixed (no growth)";
  return method;
}

/// Sort rank of a method: AE, A, none, then the rest by name.
[[nodiscard]] inline int methodRank(const std::string& method) {
  if (method == "ae") return 0;
  if (method == "a") return 1;
  if (method == "none") return 2;
  return 3;
}

namespace detail {

[[nodiscard]] inline std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(concat(p.string(), ": cannot open for reading"));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

[[nodiscard]] inline std::optional<long> digitsOf(const std::string& name) {
  std::string d;
  for (const char c : name)
    if (c >= '0' && c <= '9') d += c;
  if (d.empty() || d.size() > 9) return std::nullopt;
  return std::stol(d);
}

/// Trial number in a file name like "trajectory-trial-01564.csv", or none.
[[nodiscard]] inline std::optional<long> trialOfFileName(const std::string& name) {
  const auto k = name.find("trial");
  if (k == std::string::npos) return std::nullopt;
  return digitsOf(name.substr(k));
}

[[nodiscard]] inline bool isTrajectoryFile(const std::filesystem::path& p) {
  const std::string n = p.filename().string();
  return p.extension() == ".csv" && (n.rfind("trajectory", 0) == 0 || n.rfind("replay", 0) == 0);
}

}  // namespace detail

/// Reads one run folder. Throws std::runtime_error naming the file (and line)
/// of the first problem.
[[nodiscard]] inline RunFolder readRunFolder(const std::filesystem::path& dir) {
  RunFolder run;
  run.path = dir;
  const std::string monitorPath = (dir / "monitor.csv").string();
  const CsvTable m = CsvTable::read(monitorPath);
  for (const auto& [text, line] : m.comments()) {
    if (text.find_first_not_of(" \t") == std::string::npos || text.front() != '{') continue;
    const JsonValue head = JsonValue::parse(text, monitorPath, line, 2);
    if (const JsonValue* env = head.find("env_id"); env && env->isString())
      run.task = env->string();
  }
  run.ret = m.numbers("r");
  run.length = m.numbers("l");
  const std::vector<double> ok = m.numbers("success");
  run.actorUnits = m.numbers("actor_units");
  run.criticUnits = m.numbers("critic_units");
  std::vector<double> trials;
  if (m.hasColumn("trial")) trials = m.numbers("trial");
  for (std::size_t i = 0; i < m.rows(); ++i) {
    const auto where = [&] { return concat(monitorPath, ":", m.lineOf(i), ": "); };
    if (ok[i] != 0.0 && ok[i] != 1.0)
      throw std::runtime_error(concat(where(), "column 'success': expected 0 or 1, got ", ok[i]));
    run.success.push_back(static_cast<int>(ok[i]));
    const double t = trials.empty() ? static_cast<double>(i + 1) : trials[i];
    if (t != std::floor(t) || t < 1 || (!run.trial.empty() && t <= run.trial.back()))
      throw std::runtime_error(concat(where(), "column 'trial': expected an integer above ",
                                      run.trial.empty() ? 0 : run.trial.back(), ", got ", t));
    run.trial.push_back(static_cast<long>(t));
    if (run.actorUnits[i] < 0 || run.criticUnits[i] < 0)
      throw std::runtime_error(concat(where(), "unit counts must be >= 0"));
  }

  const std::filesystem::path summaryPath = dir / "summary.json";
  if (std::filesystem::exists(summaryPath)) {
    const std::string sp = summaryPath.string();
    const JsonValue s = JsonValue::parse(detail::readText(summaryPath), sp);
    if (!s.isObject()) throw std::runtime_error(concat(sp, ": expected a JSON object"));
    run.hasSummary = true;
    const auto typeError = [&](const char* key, const char* expected) {
      throw std::runtime_error(concat(sp, ": key '", key, "': expected ", expected));
    };
    if (const JsonValue* g = s.find("growth")) {
      if (!g->isString()) typeError("growth", "a string");
      run.method = g->string();
    }
    if (const JsonValue* t = s.find("task")) {
      if (!t->isString()) typeError("task", "a string");
      run.task = t->string();
    }
    if (const JsonValue* v = s.find("seed")) {
      if (!v->isNumber() || v->number() != std::floor(v->number())) typeError("seed", "an integer");
      run.seed = static_cast<long>(v->number());
    }
    if (const JsonValue* v = s.find("first_success_trial")) {
      if (v->isNumber())
        run.summaryFirstSuccess = static_cast<long>(v->number());
      else if (!v->isNull())
        typeError("first_success_trial", "an integer or null");
    }
    if (const JsonValue* v = s.find("eval_mean_return"); v && v->isNumber())
      run.evalMeanReturn = v->number();
    if (const JsonValue* v = s.find("best_eval_success_rate"); v && v->isNumber())
      run.bestEvalSuccessRate = v->number();
    if (const JsonValue* v = s.find("stopped_at_trial"); v && !v->isNull()) {
      if (!v->isNumber() || v->number() != std::floor(v->number()) || v->number() < 0)
        typeError("stopped_at_trial", "a whole number or null");
      if (run.trial.empty() || v->number() != static_cast<double>(run.trial.back()))
        throw std::runtime_error(concat(sp, ": key 'stopped_at_trial': expected the last trial of ",
                                        monitorPath, " (",
                                        run.trial.empty() ? std::string("none, it has no trial")
                                                          : std::to_string(run.trial.back()),
                                        "), got ", v->number()));
      run.stoppedAtTrial = static_cast<long>(v->number());
    }
    for (const auto& [key, field] :
         {std::pair{"eval_episodes", &run.evalEpisodes},
          std::pair{"eval_successes", &run.evalSuccesses},
          std::pair{"perturbed_eval_episodes", &run.perturbedEpisodes},
          std::pair{"perturbed_eval_successes", &run.perturbedSuccesses}})
      if (const JsonValue* v = s.find(key); v && v->isNumber())
        *field = static_cast<long>(v->number());
  }
  if (run.method.empty()) run.method = dir.parent_path().filename().string();
  if (!run.seed) run.seed = detail::digitsOf(dir.filename().string());
  if (run.task.empty()) run.task = dir.parent_path().parent_path().filename().string();

  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && detail::isTrajectoryFile(e.path()))
      run.trajectories.push_back(e.path());
  std::sort(run.trajectories.begin(), run.trajectories.end());
  return run;
}

/// Every folder at or below root that holds a monitor.csv, read and sorted
/// by (task, method, seed). Throws std::runtime_error when root is not a
/// folder or holds no run.
[[nodiscard]] inline std::vector<RunFolder> findRunFolders(const std::filesystem::path& root) {
  if (!std::filesystem::is_directory(root))
    throw std::runtime_error(concat(root.string(), ": not a folder"));
  std::vector<std::filesystem::path> dirs;
  if (std::filesystem::exists(root / "monitor.csv")) dirs.push_back(root);
  for (const auto& e : std::filesystem::recursive_directory_iterator(
           root, std::filesystem::directory_options::skip_permission_denied))
    if (e.is_directory() && std::filesystem::exists(e.path() / "monitor.csv"))
      dirs.push_back(e.path());
  if (dirs.empty())
    throw std::runtime_error(
        concat(root.string(), ": no run folder (a folder holding monitor.csv) found below it"));
  std::vector<RunFolder> runs;
  for (const auto& d : dirs) runs.push_back(readRunFolder(d));
  std::sort(runs.begin(), runs.end(), [](const RunFolder& a, const RunFolder& b) {
    if (a.task != b.task) return a.task < b.task;
    if (a.method != b.method) {
      if (methodRank(a.method) != methodRank(b.method))
        return methodRank(a.method) < methodRank(b.method);
      return a.method < b.method;
    }
    if (a.seed != b.seed) return a.seed < b.seed;
    return a.path < b.path;
  });
  return runs;
}

}  // namespace aegsbfn::tools
