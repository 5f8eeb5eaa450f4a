// method_summary.hpp - MethodSummary, the aggregate of all seeds of one
// method of one task (the numbers the paper reports for its 20 repetitions,
// ALGORITHM.md §5: first successful trial, actor/critic units at the end,
// AE-GSBFN vs A-GSBFN), and its JSON and plain-text renderings.
// No paper equation.
//
// Per run, from monitor.csv: the first trial with success = 1, the actor and
// critic unit counts of the last row, and the success rate over the last
// min(100, trials) rows. Per method: the number of seeds, how many had a
// success, median/min/max of the first successful trial over the seeds that
// had one, and mean +- sd (seed_band.hpp conventions) of the rest over the
// seeds with at least one trial.
//
// Thread safety: pure functions.
#pragma once

#include <cmath>
#include <cstdio>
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
  MeanSd trials;  ///< trials per run
  MeanSd actorUnits;
  MeanSd criticUnits;
  MeanSd successRateLast100;
  MeanSd evalMeanReturn;  ///< over runs whose summary.json has it
};

/// Groups runs by (task, method), in the order of findRunFolders().
[[nodiscard]] inline std::vector<MethodSummary> summarizeMethods(const std::vector<RunFolder>& runs,
                                                                 std::size_t lastWindow = 100) {
  std::vector<MethodSummary> out;
  std::vector<std::vector<const RunFolder*>> groups;
  for (const RunFolder& r : runs) {
    std::size_t g = 0;
    while (g < out.size() && !(out[g].task == r.task && out[g].method == r.method)) ++g;
    if (g == out.size()) {
      out.push_back({});
      out.back().task = r.task;
      out.back().method = r.method;
      out.back().label = methodLabel(r.method);
      groups.emplace_back();
    }
    groups[g].push_back(&r);
  }
  for (std::size_t g = 0; g < out.size(); ++g) {
    MethodSummary& s = out[g];
    std::vector<double> first, trials, actor, critic, rate, eval;
    for (const RunFolder* r : groups[g]) {
      ++s.runs;
      if (r->seed) s.seeds.push_back(*r->seed);
      if (r->evalMeanReturn) eval.push_back(*r->evalMeanReturn);
      if (r->trial.empty()) {
        ++s.emptyRuns;
        continue;
      }
      if (const auto f = r->firstSuccessTrial()) {
        ++s.succeeded;
        first.push_back(static_cast<double>(*f));
      }
      trials.push_back(static_cast<double>(r->trial.size()));
      actor.push_back(r->actorUnits.back());
      critic.push_back(r->criticUnits.back());
      const std::size_t n = r->success.size(), w = std::min(lastWindow, n);
      double hits = 0;
      for (std::size_t i = n - w; i < n; ++i) hits += r->success[i];
      rate.push_back(hits / static_cast<double>(w));
    }
    if (!first.empty()) {
      s.firstSuccessMedian = median(first);
      s.firstSuccessMin = *std::min_element(first.begin(), first.end());
      s.firstSuccessMax = *std::max_element(first.begin(), first.end());
    }
    s.trials = meanSd(trials);
    s.actorUnits = meanSd(actor);
    s.criticUnits = meanSd(critic);
    s.successRateLast100 = meanSd(rate);
    s.evalMeanReturn = meanSd(eval);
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

}  // namespace detail

/// The aggregate as a JSON document: {"methods": [ {...}, ... ]}.
[[nodiscard]] inline std::string summaryJson(const std::vector<MethodSummary>& all) {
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
      << ", \"max\": " << jsonNumber(s.firstSuccessMax) << "},\n";
    o << "      \"trials\": " << jsonMeanSd(s.trials) << ",\n";
    o << "      \"actor_units_last\": " << jsonMeanSd(s.actorUnits) << ",\n";
    o << "      \"critic_units_last\": " << jsonMeanSd(s.criticUnits) << ",\n";
    o << "      \"success_rate_last_100\": " << jsonMeanSd(s.successRateLast100) << ",\n";
    o << "      \"eval_mean_return\": " << jsonMeanSd(s.evalMeanReturn) << "\n";
    o << "    }";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

/// The aggregate as a fixed-width text table, one row per (task, method).
[[nodiscard]] inline std::string summaryTable(const std::vector<MethodSummary>& all) {
  using detail::fixed;
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line, "%-10s %-18s %5s %9s %26s %17s %17s %15s\n", "task", "method",
                "seeds", "succeeded", "first success med/min/max", "actor units", "critic units",
                "success last100");
  o << line;
  for (const MethodSummary& s : all) {
    const std::string firsts = fixed(s.firstSuccessMedian, 1) + " / " +
                               fixed(s.firstSuccessMin, 0) + " / " + fixed(s.firstSuccessMax, 0);
    const std::string actor = fixed(s.actorUnits.mean, 2) + " +- " + fixed(s.actorUnits.sd, 2);
    const std::string critic = fixed(s.criticUnits.mean, 2) + " +- " + fixed(s.criticUnits.sd, 2);
    const std::string rate =
        fixed(s.successRateLast100.mean, 3) + " +- " + fixed(s.successRateLast100.sd, 3);
    const std::string succ = concat(s.succeeded, "/", s.runs);
    std::snprintf(line, sizeof line, "%-10s %-18s %5zu %9s %26s %17s %17s %15s\n", s.task.c_str(),
                  s.label.c_str(), s.runs, succ.c_str(), firsts.c_str(), actor.c_str(),
                  critic.c_str(), rate.c_str());
    o << line;
  }
  return o.str();
}

}  // namespace aegsbfn::tools
