// stamping_figures.hpp - the figures of one stamping trial (docs/stamping.md,
// the paper's §4.2): the lateral waist position p(t) against the template's
// (Fig. 15) with its dominant period, the right hip roll measured against the
// ideal (Fig. 16), the idle foot's clearance, all from a steps CSV
// (steps_log.hpp); and front-view stick figures of the 3-D trajectory
// (Fig. 13, front_figure.hpp). No paper equation.
//
// Curves longer than FigureOptions::maxPoints are thinned as in figures.hpp.
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "figures.hpp"
#include "front_figure.hpp"
#include "period.hpp"
#include "steps_log.hpp"
#include "svg_plot.hpp"
#include "trajectory.hpp"

namespace aegsbfn::tools {

/// The dominant periods of p(t) and p_ideal(t) of one trial.
struct LateralPeriods {
  PeriodEstimate p;
  PeriodEstimate pIdeal;
};

/// Throws std::runtime_error naming the file when its times are not evenly
/// spaced.
[[nodiscard]] inline LateralPeriods lateralPeriods(const StepsLog& log, const FigureOptions& fo) {
  try {
    return {dominantPeriod(log.time(), log.p(), fo.period),
            dominantPeriod(log.time(), log.pIdeal(), fo.period)};
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(concat(log.path(), ": column 't': ", e.what()));
  }
}

/// "dominant period of p 2.60 s (autocorrelation 0.73), of p_ideal 2.60 s
/// (...); template gait cycle 2.562 s", or "none (reason)" for a missing one.
[[nodiscard]] inline std::string periodText(const LateralPeriods& lp, const FigureOptions& fo) {
  const auto one = [](const PeriodEstimate& e) {
    if (!e.period) return concat("none (", e.why, ")");
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f s (autocorrelation %.2f)", *e.period, e.correlation);
    return std::string(buf);
  };
  return concat("dominant period of p ", one(lp.p), ", of p_ideal ", one(lp.pIdeal),
                "; template gait cycle ", detail::shortNumber(fo.gaitCycle), " s");
}

namespace detail {

/// A series of scale * v over t, thinned to fo.maxPoints.
[[nodiscard]] inline SvgSeries timeSeries(std::string label, std::size_t colour,
                                          const std::vector<double>& t,
                                          const std::vector<double>& v, double scale,
                                          const FigureOptions& fo) {
  SvgSeries s;
  s.label = std::move(label);
  s.color = SvgPlot::color(colour);
  for (const std::size_t i : thinned(t.size(), fo.maxPoints)) {
    s.x.push_back(t[i]);
    s.y.push_back(scale * v[i]);
  }
  return s;
}

[[nodiscard]] inline SvgPlot::Options trialPlot(const StepsLog& log, const std::string& what,
                                                const std::string& yLabel) {
  SvgPlot::Options o;
  o.title = concat(what, ", ", std::filesystem::path(log.path()).filename().string());
  o.xLabel = "time in the trial (s)";
  o.yLabel = yLabel;
  return o;
}

/// Two series, measured (solid) and ideal (dashed), scaled.
[[nodiscard]] inline SvgPlot againstIdeal(SvgPlot::Options o, const StepsLog& log,
                                          const std::vector<double>& measured,
                                          const std::vector<double>& ideal,
                                          const std::array<std::string, 2>& labels, double scale,
                                          const FigureOptions& fo) {
  SvgPlot plot(std::move(o));
  plot.add(timeSeries(labels[0], 0, log.time(), measured, scale, fo));
  SvgSeries i = timeSeries(labels[1], 1, log.time(), ideal, scale, fo);
  i.dashed = true;
  plot.add(std::move(i));
  return plot;
}

}  // namespace detail

/// p(t) and p_ideal(t), mm, over the trial (Fig. 15), with the periods of
/// lateralPeriods() in the note.
[[nodiscard]] inline SvgPlot lateralFigure(const StepsLog& log, const LateralPeriods& lp,
                                           const FigureOptions& fo) {
  SvgPlot plot = detail::againstIdeal(
      detail::trialPlot(log, "Lateral waist position p(t)", "lateral waist position p (mm)"), log,
      log.p(), log.pIdeal(), {"p (policy)", "p_ideal (template)"}, 1000.0, fo);
  plot.setNote(periodText(lp, fo));
  return plot;
}

/// The right hip roll measured and ideal, deg, over the trial (Fig. 16).
[[nodiscard]] inline SvgPlot hipRollFigure(const StepsLog& log, const FigureOptions& fo) {
  SvgPlot plot = detail::againstIdeal(
      detail::trialPlot(log, "Right hip roll", "right hip roll (deg)"), log, log.hipRoll(),
      log.hipRollIdeal(), {"r_hip_roll (measured)", "r_hip_roll_ideal (template)"},
      180.0 / std::numbers::pi, fo);
  plot.setNote("roll > 0 moves the foot to the robot's left of the waist");
  return plot;
}

/// The idle foot's clearance (its lowest sole sphere above the floor, < 0
/// while it sinks into the penalty contact), mm, over the trial; the note
/// gives its peak.
[[nodiscard]] inline SvgPlot clearanceFigure(const StepsLog& log, const FigureOptions& fo) {
  SvgPlot plot(
      detail::trialPlot(log, "Idle foot clearance", "idle foot clearance above the floor (mm)"));
  plot.add(detail::timeSeries("idle_clearance", 0, log.time(), log.clearance(), 1000.0, fo));
  const auto top = std::max_element(log.clearance().begin(), log.clearance().end());
  const auto i = static_cast<std::size_t>(top - log.clearance().begin());
  char buf[96];
  std::snprintf(buf, sizeof buf, "peak %.1f mm at t = %.2f s", 1000.0 * *top, log.time()[i]);
  plot.setNote(buf);
  return plot;
}

/// True for a trajectory of the 3-D plant (a hip roll column: `hip_roll` or
/// `*_hip_roll`), false for the sagittal stand-up's.
[[nodiscard]] inline bool isFrontViewTrajectory(const Trajectory& traj) {
  return traj.resolve("hip_roll").has_value();
}

/// Front-view stick figures of a 3-D trajectory at the given times (s),
/// side by side, each shifted by `spacing` m to the right of the previous one
/// (Fig. 13). Times outside the recording are listed in `skipped`.
[[nodiscard]] inline std::optional<SvgPlot> frontStickFigure(
    const Trajectory& traj, const FrontKinematics& fk, const std::vector<double>& times,
    std::vector<double>& skipped, std::string& why, double spacing = 0.3) {
  if (traj.rows() == 0) {
    why = concat(traj.path(), " has no rows");
    return std::nullopt;
  }
  const auto rows = detail::snapshotRows(traj, times, skipped);
  if (rows.empty()) {
    why = detail::noSnapshotReason(traj);
    return std::nullopt;
  }
  SvgPlot::Options o;
  o.title = concat("Front view of ", std::filesystem::path(traj.path()).filename().string());
  o.xLabel = concat("y, lateral (m), the robot's left to the right; snapshot k is shifted by k * ",
                    detail::shortNumber(spacing), " m");
  o.yLabel = "z, height above the floor (m)";
  o.equalAspect = true;
  o.height = 420;
  o.width = std::max(520.0, 150.0 * static_cast<double>(rows.size()) + 100);
  SvgPlot plot(o);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const FrontFigure f = fk.fromRow(traj, rows[k]);
    const double dy = spacing * static_cast<double>(k);
    const auto line = [&](const std::vector<FrontFigure::Point>& pts, std::string label) {
      SvgSeries s;
      s.label = std::move(label);
      s.color = SvgPlot::color(k);
      s.width = 2.5;
      for (const auto& p : pts) {
        s.x.push_back(p.y + dy);
        s.y.push_back(p.z);
        lo = std::min(lo, s.x.back());
        hi = std::max(hi, s.x.back());
      }
      plot.add(std::move(s));
    };
    char buf[48];
    std::snprintf(buf, sizeof buf, "t = %.2f s", traj.time()[rows[k]]);
    line(f.legLine(), buf);
    line(f.trunkLine(), "");
    for (const auto& leg : f.legs) line({leg.soleRight, leg.soleLeft}, "");
    plot.addText(f.neck.y + dy, f.neck.z + 0.04, buf);
  }
  SvgSeries floor;
  floor.color = "#888";
  floor.width = 1.0;
  floor.x = {lo - 0.05, hi + 0.05};
  floor.y = {0.0, 0.0};
  plot.add(std::move(floor));
  plot.setNote(
      "legs: sole - ankle - knee - hip - hip - knee - ankle - sole; trunk: pelvis - chest - "
      "neck - shoulders; soles edge to edge; grey: floor");
  return plot;
}

}  // namespace aegsbfn::tools
