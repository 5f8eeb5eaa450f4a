// figures.hpp - the figures of the stand-up experiment built from run
// folders (docs/reproducing.md): units vs trial (the paper's Fig. 9), success
// rate and return vs trial, chest height over time in successful trials
// (Figs. 10-11) and stick-figure snapshots (Fig. 7). No paper equation.
//
// Each function takes the runs of one task and returns the plot, or
// std::nullopt when there is nothing to draw, with the reason in `why`.
// Curves over seeds follow seed_band.hpp (mean +- sample sd, row by row
// over the trials every run of the method has). A run that the stop rule
// run.stop_when_kept ended (RunFolder::stoppedAtTrial) has a frozen
// learner: its plotted series (units, or the moving mean of success, return
// or length) is carried forward with its last value to the longest run, and
// the note says so; a shorter run without a stop (still going) cuts the
// curve at its length. A curve longer than
// maxPoints (>= 2) is thinned to every k-th trial, k = ceil((n - 1) /
// (maxPoints - 1)), the last trial always kept.
//
// Thread safety: pure functions.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "period.hpp"
#include "run_folder.hpp"
#include "seed_band.hpp"
#include "stick_figure.hpp"
#include "svg_plot.hpp"
#include "trajectory.hpp"

namespace aegsbfn::tools {

struct FigureOptions {
  std::size_t window = 100;      ///< trials, moving window of success rate and return
  std::size_t maxPoints = 2000;  ///< per curve
  double lStand = 0.35;          ///< m, chest height standing (reference line)
  double lDown = 0.20;           ///< m, chest height fallen (reference line)
  bool allTrajectories = false;  ///< chest height: also trajectories without a successful trial
  StickFigure::Geometry geometry;
  double gaitCycle = 2.562;  ///< s, the stamping template's gait cycle (models/hoap1/README.md)
  PeriodOptions period;      ///< dominant period of the stamping's p(t)
};

/// Runs grouped by method, in input order.
[[nodiscard]] inline std::vector<std::pair<std::string, std::vector<const RunFolder*>>> byMethod(
    const std::vector<const RunFolder*>& runs) {
  std::vector<std::pair<std::string, std::vector<const RunFolder*>>> g;
  for (const RunFolder* r : runs) {
    std::size_t i = 0;
    while (i < g.size() && g[i].first != r->method) ++i;
    if (i == g.size()) g.push_back({r->method, {}});
    g[i].second.push_back(r);
  }
  return g;
}

namespace detail {

[[nodiscard]] inline std::string shortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

[[nodiscard]] inline std::vector<std::size_t> thinned(std::size_t n, std::size_t maxPoints) {
  std::vector<std::size_t> idx;
  if (n == 0) return idx;
  const std::size_t m = std::max<std::size_t>(maxPoints, 2);
  const std::size_t k = n <= m ? 1 : (n - 1 + m - 2) / (m - 1);
  for (std::size_t i = 0; i < n; i += k) idx.push_back(i);
  if (idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

/// The rows nearest to the times that lie in the recording (within half a
/// sample of its ends); the other times are appended to `skipped`.
[[nodiscard]] inline std::vector<std::size_t> snapshotRows(const Trajectory& traj,
                                                           const std::vector<double>& times,
                                                           std::vector<double>& skipped) {
  const double t0 = traj.time().front(), t1 = traj.time().back();
  const double tolerance = traj.rows() > 1 ? (t1 - t0) / static_cast<double>(traj.rows() - 1) : 0;
  std::vector<std::size_t> rows;
  for (const double t : times) {
    if (t >= t0 - 0.5 * tolerance && t <= t1 + 0.5 * tolerance)
      rows.push_back(traj.rowAt(t));
    else
      skipped.push_back(t);
  }
  return rows;
}

[[nodiscard]] inline std::string noSnapshotReason(const Trajectory& traj) {
  return concat("no snapshot time lies in the recording (", traj.time().front(), " .. ",
                traj.time().back(), " s)");
}

/// One mean +- sd series per method of f(run) -> per-trial values.
template <class F>
std::optional<SvgPlot> bandFigure(const std::vector<const RunFolder*>& runs, SvgPlot::Options o,
                                  const FigureOptions& fo, F perRun, std::string& why) {
  SvgPlot plot(std::move(o));
  std::string note = "mean +- sd over seeds:";
  std::size_t colour = 0;
  for (const auto& [method, group] : byMethod(runs)) {
    std::vector<std::vector<double>> series;
    std::vector<bool> carry;
    std::vector<double> x;
    for (const RunFolder* r : group) {
      if (r->trial.empty()) continue;
      series.push_back(perRun(*r));
      carry.push_back(r->stoppedAtTrial.has_value());
      if (r->trial.size() > x.size()) x.assign(r->trial.begin(), r->trial.end());
    }
    const std::size_t c = colour++;
    const SeedBand b = SeedBand::over(x, series, carry);
    if (b.x.empty()) continue;
    SvgSeries s;
    s.label = methodLabel(method);
    s.color = SvgPlot::color(c);
    for (const std::size_t i : thinned(b.x.size(), fo.maxPoints)) {
      s.x.push_back(b.x[i]);
      s.y.push_back(b.mean[i]);
      s.lower.push_back(b.mean[i] - b.sd[i]);
      s.upper.push_back(b.mean[i] + b.sd[i]);
    }
    note += concat(" ", s.label, " ", b.seeds, " seeds, ", b.x.size(), " trials");
    if (b.carried)
      note += concat(" (", b.carried, b.carried == 1 ? " run" : " runs",
                     " stopped by run.stop_when_kept carried forward)");
    if (b.truncatedFrom) note += concat(" (cut from ", b.truncatedFrom, " to the shortest run)");
    note += ";";
    plot.add(std::move(s));
  }
  if (plot.seriesCount() == 0) {
    why = "no run has any trial";
    return std::nullopt;
  }
  note.pop_back();
  plot.setNote(note);
  return plot;
}

}  // namespace detail

/// Actor (which = "actor") or critic ("critic") units vs trial (Fig. 9).
[[nodiscard]] inline std::optional<SvgPlot> unitsFigure(const std::vector<const RunFolder*>& runs,
                                                        const std::string& which,
                                                        const FigureOptions& fo, std::string& why) {
  const bool actor = which == "actor";
  SvgPlot::Options o;
  o.title = concat(actor ? "Actor" : "Critic", " units vs trial (", runs.front()->task, ")");
  o.xLabel = "trial";
  o.yLabel = concat(actor ? "actor" : "critic", " basis functions (units)");
  o.yMin = 0.0;
  return detail::bandFigure(
      runs, o, fo, [&](const RunFolder& r) { return actor ? r.actorUnits : r.criticUnits; }, why);
}

/// Success rate over a moving window of trials vs trial. A stopped run is
/// carried forward with its last moving-mean value, not with made-up 0/1
/// outcomes: the frozen controller goes on at the success rate its last
/// window of learning trials measured (padding the raw outcomes with the
/// last trial's would invent `window` trials of one outcome and move the
/// curve to 0 or 1, beyond any rate the monitor recorded).
[[nodiscard]] inline std::optional<SvgPlot> successRateFigure(
    const std::vector<const RunFolder*>& runs, const FigureOptions& fo, std::string& why) {
  SvgPlot::Options o;
  o.title = concat("Success rate vs trial (", runs.front()->task, ")");
  o.xLabel = "trial";
  o.yLabel = concat("success rate over the last ", fo.window, " trials (fraction)");
  o.yMin = -0.02;
  o.yMax = 1.02;
  return detail::bandFigure(
      runs, o, fo,
      [&](const RunFolder& r) {
        return movingMean(std::vector<double>(r.success.begin(), r.success.end()), fo.window);
      },
      why);
}

/// Return per trial (moving mean over the window) vs trial.
[[nodiscard]] inline std::optional<SvgPlot> returnFigure(const std::vector<const RunFolder*>& runs,
                                                         const FigureOptions& fo,
                                                         std::string& why) {
  SvgPlot::Options o;
  o.title = concat("Return vs trial (", runs.front()->task, ")");
  o.xLabel = "trial";
  o.yLabel = concat("return, moving mean over ", fo.window, " trials (reward sum)");
  return detail::bandFigure(
      runs, o, fo, [&](const RunFolder& r) { return movingMean(r.ret, fo.window); }, why);
}

/// Trial length (monitor.csv's l, control steps; moving mean over the
/// window) vs trial: the stamping's time to fall in steps of agent.dt
/// (Fig. 14; 1790 steps are the full 17.9 s), the stand-up's steps before a
/// fall or the end.
[[nodiscard]] inline std::optional<SvgPlot> lengthFigure(const std::vector<const RunFolder*>& runs,
                                                         const FigureOptions& fo,
                                                         std::string& why) {
  SvgPlot::Options o;
  o.title = concat("Trial length vs trial (", runs.front()->task, ")");
  o.xLabel = "trial";
  o.yLabel = concat("trial length, moving mean over ", fo.window, " trials (control steps)");
  o.yMin = 0.0;
  return detail::bandFigure(
      runs, o, fo, [&](const RunFolder& r) { return movingMean(r.length, fo.window); }, why);
}

/// Chest height over time, one thin line per trajectory of a successful
/// trial (file name "...trial-NNNNN..." whose monitor row has success = 1),
/// coloured per method (Figs. 10-11). With fo.allTrajectories every
/// trajectory CSV is drawn.
[[nodiscard]] inline std::optional<SvgPlot> chestHeightFigure(
    const std::vector<const RunFolder*>& runs, const FigureOptions& fo, std::string& why) {
  SvgPlot::Options o;
  o.title = concat("Chest height over time", fo.allTrajectories ? "" : " in successful trials",
                   " (", runs.front()->task, ")");
  o.xLabel = "time in the trial (s)";
  o.yLabel = "chest height (m)";
  o.yMin = 0.0;
  SvgPlot plot(o);
  std::size_t colour = 0, drawn = 0, seen = 0;
  std::string note = "trajectories drawn:";
  for (const auto& [method, group] : byMethod(runs)) {
    const std::string label = methodLabel(method);
    const std::string c = SvgPlot::color(colour++);
    std::size_t n = 0;
    for (const RunFolder* r : group)
      for (const auto& file : r->trajectories) {
        ++seen;
        const auto t = detail::trialOfFileName(file.filename().string());
        if (!fo.allTrajectories && !(t && r->trialSucceeded(*t))) continue;
        const Trajectory traj(file.string());
        SvgSeries s;
        s.label = label;
        s.color = c;
        s.width = 1.2;
        s.opacity = 0.8;
        const auto h = traj.chestHeight();
        for (const std::size_t i : detail::thinned(traj.rows(), fo.maxPoints)) {
          s.x.push_back(traj.time()[i]);
          s.y.push_back(h[i]);
        }
        plot.add(std::move(s));
        ++n;
      }
    drawn += n;
    note += concat(" ", label, " ", n, ";");
  }
  if (drawn == 0) {
    why = seen == 0 ? "no trajectory CSV in the run folders"
                    : concat(seen,
                             " trajectory CSV(s), none of a successful trial "
                             "(use --all-trajectories to draw them anyway)");
    return std::nullopt;
  }
  plot.addHorizontalLine(fo.lStand, concat("l_stand = ", detail::shortNumber(fo.lStand), " m"));
  plot.addHorizontalLine(fo.lDown, concat("l_down = ", detail::shortNumber(fo.lDown), " m"));
  note.pop_back();
  plot.setNote(note);
  return plot;
}

/// Stick figures of a trajectory at the given times (s), drawn side by side,
/// each shifted by `spacing` m to the right of the previous one (Fig. 7).
/// Times outside the recording are left out and listed in `skipped`.
[[nodiscard]] inline std::optional<SvgPlot> stickFigure(const Trajectory& traj,
                                                        const std::vector<double>& times,
                                                        const FigureOptions& fo,
                                                        std::vector<double>& skipped,
                                                        std::string& why, double spacing = 0.35) {
  if (traj.rows() == 0) {
    why = concat(traj.path(), " has no rows");
    return std::nullopt;
  }
  const auto rows = detail::snapshotRows(traj, times, skipped);
  SvgPlot::Options o;
  o.title = concat("Stick figures of ", std::filesystem::path(traj.path()).filename().string());
  o.xLabel = concat("x (m); snapshot k is drawn shifted right by k * ",
                    detail::shortNumber(spacing), " m");
  o.yLabel = "z, height above the floor (m)";
  o.equalAspect = true;
  o.height = 420;
  o.width = std::max(520.0, 170.0 * static_cast<double>(times.size()) + 100);
  SvgPlot plot(o);
  std::size_t k = 0;
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
  for (const std::size_t row : rows) {
    const StickFigure f = StickFigure::fromRow(traj, row, fo.geometry);
    SvgSeries s;
    char buf[48];
    std::snprintf(buf, sizeof buf, "t = %.2f s", traj.time()[row]);
    s.label = buf;
    s.color = SvgPlot::color(k);
    s.width = 2.5;
    double top = 0.0;
    for (const auto& p : f.points) {
      s.x.push_back(p.x + spacing * static_cast<double>(k));
      s.y.push_back(p.z);
      top = std::max(top, p.z);
      xlo = std::min(xlo, s.x.back());
      xhi = std::max(xhi, s.x.back());
    }
    plot.addText(f.points[2].x + spacing * static_cast<double>(k), top + 0.03, buf);
    plot.add(std::move(s));
    ++k;
  }
  if (k == 0) {
    why = detail::noSnapshotReason(traj);
    return std::nullopt;
  }
  SvgSeries floor;
  floor.color = "#888";
  floor.width = 1.0;
  floor.x = {xlo - 0.05, xhi + 0.05};
  floor.y = {0.0, 0.0};
  plot.add(std::move(floor));
  plot.setNote("stick: toe - heel - ankle - knee - hip - head; grey: floor");
  return plot;
}

}  // namespace aegsbfn::tools
