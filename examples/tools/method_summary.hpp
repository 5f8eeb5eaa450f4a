// method_summary.hpp - MethodSummary, the aggregate of all seeds of one
// method of one task (the numbers the paper reports for its 20 repetitions,
// docs/reproducing.md: first successful trial, actor/critic units at the end,
// AE-GSBFN vs A-GSBFN), and its JSON and plain-text renderings.
// No paper equation.
//
// Per run, from monitor.csv: the first trial with success = 1, the number of
// successful trials, the actor and critic unit counts of the last row (and,
// if asked, of a given trial), and the success rate over the last
// min(100, trials) rows. A run that the stop rule run.stop_when_kept ended
// (RunFolder::stoppedAtTrial) before the asked trial has a frozen learner,
// so its last row stands for that trial; a run that merely has not reached
// it is left out. Per method: the number of seeds, how many had a
// success, median/min/max of the first successful trial over the seeds that
// had one, its median over all seeds (a seed without a success counts as
// later than any trial), and mean +- sd (seed_band.hpp conventions) of the
// rest over the seeds with at least one trial. From summary.json: how many
// runs' final greedy controller stood in every evaluation episode, and the
// perturbed-start success rate (mean +- sd, and runs at >= 90 %); how many
// runs the stop rule ended and the median/min/max of the trial they stopped
// at.
//
// PairedComparison compares two methods of a task seed by seed (the seeds
// both have, with at least one trial each): on how many seeds the first
// ends with fewer actor / critic units than the second, and the mean +- sd
// of the per-seed difference (first - second) with its paired t statistic
// mean / (sd / sqrt(n)).
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "json_value.hpp"
#include "run_folder.hpp"
#include "seed_band.hpp"

namespace aegsbfn::tools {

struct MethodSummary {
  std::string task;
  std::string method;
  std::string label;
  std::vector<long> seeds;  ///< seed numbers known (runs without one are still counted)
  std::size_t runs = 0;
  std::size_t emptyRuns = 0;  ///< runs without any trial yet
  std::size_t succeeded = 0;
  double firstSuccessMedian = std::numeric_limits<double>::quiet_NaN();
  double firstSuccessMin = std::numeric_limits<double>::quiet_NaN();
  double firstSuccessMax = std::numeric_limits<double>::quiet_NaN();
  /// The median over all runs with trials, a run without a success counted
  /// as +infinity (so +infinity when half or more never succeeded).
  double firstSuccessMedianAll = std::numeric_limits<double>::quiet_NaN();
  MeanSd trials;     ///< trials per run
  MeanSd successes;  ///< successful trials per run
  MeanSd actorUnits;
  MeanSd criticUnits;
  std::optional<long> unitsAtTrial;  ///< the trial of actorUnitsAt / criticUnitsAt, if asked
  /// Over the runs that reached unitsAtTrial or stopped (stoppedAtTrial)
  /// before it, the latter with their last row's units.
  MeanSd actorUnitsAt;
  MeanSd criticUnitsAt;
  std::size_t unitsAtStoppedBefore = 0;  ///< runs of actorUnitsAt that stopped before unitsAtTrial
  MeanSd successRateLast100;
  /// Runs whose success rate over the last window is at least 0.5 (the
  /// stamping's "completes the full trial in half of its last 100 trials").
  std::size_t lastWindowAtLeastHalf = 0;
  /// Mean trial length (monitor.csv l, control steps) over the last window
  /// of each run: the stamping's time to fall in steps of agent.dt.
  MeanSd lengthLast100;
  MeanSd evalMeanReturn;  ///< over runs whose summary.json has it
  /// Runs whose final greedy evaluation (summary.json eval_episodes > 0)
  /// succeeded in every episode, i.e. whose obtained controller stands up and
  /// keeps its balance, out of finalGreedyRuns runs that report one.
  std::size_t finalGreedyStands = 0;
  std::size_t finalGreedyRuns = 0;
  /// Runs whose best greedy evaluation during learning (summary.json
  /// best_eval_success_rate, --eval-every) succeeded in every episode, out of
  /// bestGreedyRuns runs that report one: the controller kept as
  /// checkpoint-best.aegc.
  std::size_t bestGreedySucceeds = 0;
  std::size_t bestGreedyRuns = 0;
  /// Success rate of the perturbed-start evaluation per run (summary.json
  /// perturbed_eval_*), over the runs that report one; and how many of them
  /// reach 90 %.
  MeanSd perturbedSuccessRate;
  std::size_t perturbedAtLeast90 = 0;
  /// Runs that the stop rule run.stop_when_kept ended before run.trials
  /// (summary.json stopped_at_trial), and the median/min/max of the trial
  /// they stopped at (NaN without one).
  std::size_t stoppedWhenKept = 0;
  double stoppedAtMedian = std::numeric_limits<double>::quiet_NaN();
  double stoppedAtMin = std::numeric_limits<double>::quiet_NaN();
  double stoppedAtMax = std::numeric_limits<double>::quiet_NaN();
};

namespace detail {

/// The median, smallest and largest of a non-empty list.
inline void medianMinMax(const std::vector<double>& v, double& med, double& lo, double& hi) {
  med = median(v);
  const auto [a, b] = std::minmax_element(v.begin(), v.end());
  lo = *a;
  hi = *b;
}

/// The runs grouped by (task, method), in the order of findRunFolders().
[[nodiscard]] inline std::vector<std::vector<const RunFolder*>> groupByMethod(
    const std::vector<RunFolder>& runs) {
  std::vector<std::vector<const RunFolder*>> groups;
  for (const RunFolder& r : runs) {
    std::size_t g = 0;
    while (g < groups.size() &&
           !(groups[g].front()->task == r.task && groups[g].front()->method == r.method))
      ++g;
    if (g == groups.size()) groups.emplace_back();
    groups[g].push_back(&r);
  }
  return groups;
}

/// The paired t statistic of per-seed differences (NaN below 2 seeds or at sd 0).
[[nodiscard]] inline double pairedT(const MeanSd& d) {
  if (d.n < 2 || !(d.sd > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return d.mean / (d.sd / std::sqrt(static_cast<double>(d.n)));
}

}  // namespace detail

/// Groups runs by (task, method), in the order of findRunFolders().
/// @param lastWindow   trials at the end of each run for the success rate
/// @param unitsAtTrial if given, also the units at this trial (a run that
///                     stopped before it counts with its last row; other
///                     runs that did not reach it are left out of that mean)
[[nodiscard]] inline std::vector<MethodSummary> summarizeMethods(
    const std::vector<RunFolder>& runs, std::size_t lastWindow = 100,
    std::optional<long> unitsAtTrial = std::nullopt) {
  const auto groups = detail::groupByMethod(runs);
  std::vector<MethodSummary> out(groups.size());
  for (std::size_t g = 0; g < out.size(); ++g) {
    MethodSummary& s = out[g];
    s.task = groups[g].front()->task;
    s.method = groups[g].front()->method;
    s.label = methodLabel(s.method);
    s.unitsAtTrial = unitsAtTrial;
    std::vector<double> first, firstAll, trials, wins, actor, critic, actorAt, criticAt, rate, eval,
        perturbed, length, stoppedAt;
    for (const RunFolder* r : groups[g]) {
      ++s.runs;
      if (r->seed) s.seeds.push_back(*r->seed);
      if (r->stoppedAtTrial) stoppedAt.push_back(static_cast<double>(*r->stoppedAtTrial));
      if (r->evalMeanReturn) eval.push_back(*r->evalMeanReturn);
      if (r->evalEpisodes && *r->evalEpisodes > 0 && r->evalSuccesses) {
        ++s.finalGreedyRuns;
        s.finalGreedyStands += *r->evalSuccesses == *r->evalEpisodes;
      }
      if (r->bestEvalSuccessRate) {
        ++s.bestGreedyRuns;
        s.bestGreedySucceeds += *r->bestEvalSuccessRate == 1.0;
      }
      if (r->perturbedEpisodes && *r->perturbedEpisodes > 0 && r->perturbedSuccesses) {
        perturbed.push_back(double(*r->perturbedSuccesses) / double(*r->perturbedEpisodes));
        s.perturbedAtLeast90 += perturbed.back() >= 0.9;
      }
      if (r->trial.empty()) {
        ++s.emptyRuns;
        continue;
      }
      const std::optional<long> f = r->firstSuccessTrial();
      if (f) {
        ++s.succeeded;
        first.push_back(static_cast<double>(*f));
      }
      firstAll.push_back(f ? static_cast<double>(*f) : std::numeric_limits<double>::infinity());
      trials.push_back(static_cast<double>(r->trial.size()));
      wins.push_back(static_cast<double>(std::count(r->success.begin(), r->success.end(), 1)));
      actor.push_back(r->actorUnits.back());
      critic.push_back(r->criticUnits.back());
      if (unitsAtTrial && r->stoppedAtTrial && *r->stoppedAtTrial < *unitsAtTrial) {
        actorAt.push_back(r->actorUnits.back());  // the learner is frozen from the stop on
        criticAt.push_back(r->criticUnits.back());
        ++s.unitsAtStoppedBefore;
      } else if (unitsAtTrial) {
        for (std::size_t i = 0; i < r->trial.size(); ++i)
          if (r->trial[i] == *unitsAtTrial) {
            actorAt.push_back(r->actorUnits[i]);
            criticAt.push_back(r->criticUnits[i]);
          }
      }
      const std::size_t n = r->success.size(), w = std::min(lastWindow, n);
      double hits = 0, steps = 0;
      for (std::size_t i = n - w; i < n; ++i) {
        hits += r->success[i];
        steps += r->length[i];
      }
      rate.push_back(hits / static_cast<double>(w));
      s.lastWindowAtLeastHalf += rate.back() >= 0.5;
      length.push_back(steps / static_cast<double>(w));
    }
    if (!first.empty())
      detail::medianMinMax(first, s.firstSuccessMedian, s.firstSuccessMin, s.firstSuccessMax);
    s.firstSuccessMedianAll = median(firstAll);
    s.trials = meanSd(trials);
    s.successes = meanSd(wins);
    s.actorUnits = meanSd(actor);
    s.criticUnits = meanSd(critic);
    s.actorUnitsAt = meanSd(actorAt);
    s.criticUnitsAt = meanSd(criticAt);
    s.successRateLast100 = meanSd(rate);
    s.lengthLast100 = meanSd(length);
    s.evalMeanReturn = meanSd(eval);
    s.perturbedSuccessRate = meanSd(perturbed);
    s.stoppedWhenKept = stoppedAt.size();
    if (!stoppedAt.empty())
      detail::medianMinMax(stoppedAt, s.stoppedAtMedian, s.stoppedAtMin, s.stoppedAtMax);
  }
  return out;
}

/// Two methods of one task compared seed by seed (see the file comment).
struct PairedComparison {
  std::string task;
  std::string first;            ///< label of the first method (in findRunFolders() order)
  std::string second;           ///< label of the second
  std::size_t seeds = 0;        ///< seeds both methods have, each run with trials
  std::size_t actorFewer = 0;   ///< seeds on which the first ends with fewer actor units
  std::size_t actorTies = 0;    ///< ... with as many
  std::size_t criticFewer = 0;  ///< the same for the critic
  std::size_t criticTies = 0;
  MeanSd actorDifference;  ///< first - second, per seed, at each run's last trial
  MeanSd criticDifference;
  double actorT = std::numeric_limits<double>::quiet_NaN();  ///< mean / (sd / sqrt(n))
  double criticT = std::numeric_limits<double>::quiet_NaN();
};

/// Every pair of methods of the same task, compared seed by seed.
[[nodiscard]] inline std::vector<PairedComparison> comparePairs(
    const std::vector<RunFolder>& runs) {
  const auto groups = detail::groupByMethod(runs);
  std::vector<PairedComparison> out;
  for (std::size_t i = 0; i < groups.size(); ++i)
    for (std::size_t j = i + 1; j < groups.size(); ++j) {
      if (groups[i].front()->task != groups[j].front()->task) continue;
      PairedComparison c;
      c.task = groups[i].front()->task;
      c.first = methodLabel(groups[i].front()->method);
      c.second = methodLabel(groups[j].front()->method);
      std::vector<double> actor, critic;
      for (const RunFolder* a : groups[i]) {
        if (!a->seed || a->trial.empty()) continue;
        for (const RunFolder* b : groups[j]) {
          if (b->seed != a->seed || b->trial.empty()) continue;
          actor.push_back(a->actorUnits.back() - b->actorUnits.back());
          critic.push_back(a->criticUnits.back() - b->criticUnits.back());
          c.actorFewer += actor.back() < 0.0;
          c.actorTies += actor.back() == 0.0;
          c.criticFewer += critic.back() < 0.0;
          c.criticTies += critic.back() == 0.0;
          break;
        }
      }
      c.seeds = actor.size();
      c.actorDifference = meanSd(actor);
      c.criticDifference = meanSd(critic);
      c.actorT = detail::pairedT(c.actorDifference);
      c.criticT = detail::pairedT(c.criticDifference);
      out.push_back(std::move(c));
    }
  return out;
}

namespace detail {

[[nodiscard]] inline std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[nodiscard]] inline std::string jsonMeanSd(const MeanSd& m) {
  return concat("{\"mean\": ", jsonNumber(m.mean), ", \"sd\": ", jsonNumber(m.sd), ", \"n\": ", m.n,
                "}");
}

[[nodiscard]] inline std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

[[nodiscard]] inline std::string fixedMeanSd(const MeanSd& m, int digits) {
  return fixed(m.mean, digits) + " +- " + fixed(m.sd, digits);
}

}  // namespace detail

/// The aggregate as a JSON document: {"methods": [ {...}, ... ], "paired": [ {...}, ... ]}.
[[nodiscard]] inline std::string summaryJson(const std::vector<MethodSummary>& all,
                                             const std::vector<PairedComparison>& pairs = {}) {
  using detail::jsonMeanSd;
  using detail::jsonNumber;
  std::ostringstream o;
  o << "{\n  \"methods\": [";
  for (std::size_t i = 0; i < all.size(); ++i) {
    const MethodSummary& s = all[i];
    o << (i ? ",\n" : "\n") << "    {\n";
    o << "      \"task\": " << JsonValue::quote(s.task) << ",\n";
    o << "      \"method\": " << JsonValue::quote(s.method) << ",\n";
    o << "      \"label\": " << JsonValue::quote(s.label) << ",\n";
    o << "      \"runs\": " << s.runs << ",\n";
    o << "      \"seeds\": [";
    for (std::size_t k = 0; k < s.seeds.size(); ++k) o << (k ? ", " : "") << s.seeds[k];
    o << "],\n";
    o << "      \"runs_without_trials\": " << s.emptyRuns << ",\n";
    o << "      \"succeeded\": " << s.succeeded << ",\n";
    o << "      \"first_success_trial\": {\"median\": " << jsonNumber(s.firstSuccessMedian)
      << ", \"min\": " << jsonNumber(s.firstSuccessMin)
      << ", \"max\": " << jsonNumber(s.firstSuccessMax)
      << ", \"median_all\": " << jsonNumber(s.firstSuccessMedianAll) << "},\n";
    o << "      \"trials\": " << jsonMeanSd(s.trials) << ",\n";
    o << "      \"successes\": " << jsonMeanSd(s.successes) << ",\n";
    if (s.unitsAtTrial)
      o << "      \"units_at_trial\": {\"trial\": " << *s.unitsAtTrial
        << ", \"actor\": " << jsonMeanSd(s.actorUnitsAt)
        << ", \"critic\": " << jsonMeanSd(s.criticUnitsAt)
        << ", \"runs_stopped_before\": " << s.unitsAtStoppedBefore << "},\n";
    o << "      \"actor_units_last\": " << jsonMeanSd(s.actorUnits) << ",\n";
    o << "      \"critic_units_last\": " << jsonMeanSd(s.criticUnits) << ",\n";
    o << "      \"success_rate_last_100\": " << jsonMeanSd(s.successRateLast100) << ",\n";
    o << "      \"runs_success_rate_last_100_at_least_half\": " << s.lastWindowAtLeastHalf << ",\n";
    o << "      \"length_last_100\": " << jsonMeanSd(s.lengthLast100) << ",\n";
    o << "      \"eval_mean_return\": " << jsonMeanSd(s.evalMeanReturn) << ",\n";
    o << "      \"final_greedy\": {\"stands\": " << s.finalGreedyStands
      << ", \"runs\": " << s.finalGreedyRuns << "},\n";
    o << "      \"best_greedy\": {\"succeeds\": " << s.bestGreedySucceeds
      << ", \"runs\": " << s.bestGreedyRuns << "},\n";
    o << "      \"perturbed_success_rate\": " << jsonMeanSd(s.perturbedSuccessRate)
      << ", \"perturbed_at_least_90\": " << s.perturbedAtLeast90 << ",\n";
    o << "      \"runs_stopped_when_kept\": " << s.stoppedWhenKept << ",\n";
    o << "      \"stopped_at_trial\": ";
    if (s.stoppedWhenKept == 0)
      o << "null\n";
    else
      o << "{\"median\": " << jsonNumber(s.stoppedAtMedian)
        << ", \"min\": " << jsonNumber(s.stoppedAtMin)
        << ", \"max\": " << jsonNumber(s.stoppedAtMax) << "}\n";
    o << "    }";
  }
  o << "\n  ],\n  \"paired\": [";
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PairedComparison& c = pairs[i];
    o << (i ? ",\n" : "\n") << "    {\"task\": " << JsonValue::quote(c.task)
      << ", \"first\": " << JsonValue::quote(c.first)
      << ", \"second\": " << JsonValue::quote(c.second) << ", \"seeds\": " << c.seeds << ",\n"
      << "     \"actor\": {\"fewer\": " << c.actorFewer << ", \"ties\": " << c.actorTies
      << ", \"difference\": " << jsonMeanSd(c.actorDifference)
      << ", \"t\": " << jsonNumber(c.actorT) << "},\n"
      << "     \"critic\": {\"fewer\": " << c.criticFewer << ", \"ties\": " << c.criticTies
      << ", \"difference\": " << jsonMeanSd(c.criticDifference)
      << ", \"t\": " << jsonNumber(c.criticT) << "}}";
  }
  o << (pairs.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return o.str();
}

/// The aggregate as a fixed-width text table, one row per (task, method),
/// followed by a line per method for the numbers that do not fit (first
/// success over all seeds, successful trials, runs stopped by
/// run.stop_when_kept, units at the asked trial) and a line per paired
/// comparison.
[[nodiscard]] inline std::string summaryTable(const std::vector<MethodSummary>& all,
                                              const std::vector<PairedComparison>& pairs = {}) {
  using detail::fixed;
  using detail::fixedMeanSd;
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %-18s %5s %9s %26s %17s %17s %15s\n", "task", "method",
                "seeds", "succeeded", "first success med/min/max", "actor units", "critic units",
                "success last100");
  o << line;
  for (const MethodSummary& s : all) {
    const std::string firsts = fixed(s.firstSuccessMedian, 1) + " / " +
                               fixed(s.firstSuccessMin, 0) + " / " + fixed(s.firstSuccessMax, 0);
    const std::string actor = fixedMeanSd(s.actorUnits, 2);
    const std::string critic = fixedMeanSd(s.criticUnits, 2);
    const std::string rate = fixedMeanSd(s.successRateLast100, 3);
    const std::string succ = concat(s.succeeded, "/", s.runs);
    std::snprintf(line, sizeof line, "%-10s %-18s %5zu %9s %26s %17s %17s %15s\n", s.task.c_str(),
                  s.label.c_str(), s.runs, succ.c_str(), firsts.c_str(), actor.c_str(),
                  critic.c_str(), rate.c_str());
    o << line;
  }
  o << "\n";
  for (const MethodSummary& s : all) {
    o << s.task << " " << s.label << ": first success, median over all seeds (none = later than "
      << "every trial) "
      << (std::isinf(s.firstSuccessMedianAll) ? std::string("none")
                                              : fixed(s.firstSuccessMedianAll, 1))
      << "; successful trials per run " << fixedMeanSd(s.successes, 2) << "; "
      << s.lastWindowAtLeastHalf << " runs succeed in at least half of their last 100 trials"
      << "; trial length over the last 100 trials " << fixedMeanSd(s.lengthLast100, 1) << " steps"
      << "; final greedy controller succeeds on " << s.finalGreedyStands << " of "
      << s.finalGreedyRuns << " runs that evaluated it";
    if (s.bestGreedyRuns > 0)
      o << "; best greedy controller during learning (checkpoint-best) succeeds on "
        << s.bestGreedySucceeds << " of " << s.bestGreedyRuns << " runs with --eval-every";
    if (s.perturbedSuccessRate.n > 0)
      o << "; perturbed starts stood " << fixedMeanSd(s.perturbedSuccessRate, 3) << " ("
        << s.perturbedSuccessRate.n << " runs, " << s.perturbedAtLeast90 << " at >= 0.9)";
    if (s.stoppedWhenKept > 0)
      o << "; " << s.stoppedWhenKept << " runs stopped by run.stop_when_kept, at trial median / "
        << "min / max " << fixed(s.stoppedAtMedian, 1) << " / " << fixed(s.stoppedAtMin, 0) << " / "
        << fixed(s.stoppedAtMax, 0);
    if (s.unitsAtTrial) {
      o << "; at trial " << *s.unitsAtTrial << " (" << s.actorUnitsAt.n << " runs";
      if (s.unitsAtStoppedBefore > 0)
        o << ", " << s.unitsAtStoppedBefore << " of them stopped earlier, with their last units";
      o << ") actor units " << fixedMeanSd(s.actorUnitsAt, 2) << ", critic units "
        << fixedMeanSd(s.criticUnitsAt, 2);
    }
    o << "\n";
  }
  for (const PairedComparison& c : pairs)
    o << c.task << " " << c.first << " vs " << c.second << ", paired by seed (" << c.seeds
      << " seeds): actor units fewer on " << c.actorFewer << ", as many on " << c.actorTies
      << ", difference " << fixedMeanSd(c.actorDifference, 2) << " (t " << fixed(c.actorT, 2)
      << "); critic units fewer on " << c.criticFewer << ", as many on " << c.criticTies
      << ", difference " << fixedMeanSd(c.criticDifference, 2) << " (t " << fixed(c.criticT, 2)
      << ")\n";
  return o.str();
}

}  // namespace aegsbfn::tools
