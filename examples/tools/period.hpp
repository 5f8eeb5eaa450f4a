// period.hpp - dominantPeriod, the period of the strongest repetition in an
// evenly sampled signal: the highest peak of its autocorrelation. It measures
// how periodic the stamping's lateral waist motion p(t) is (the paper's
// Fig. 15: p(t) of trial 986 "has become periodic"). No paper equation.
//
// Method: the mean is removed, the biased autocorrelation
//   r(k) = sum_{i=0}^{n-1-k} x_i x_{i+k} / sum_i x_i^2
// is taken at whole lags k dt, and the candidates are its local maxima with
// a lag between minPeriod and maxPeriod (default: half the signal's span)
// that are positive and rise at least `prominence` above the lowest r before
// them (a decaying r with noise bumps has none). The highest candidate wins;
// a parabola through it and its neighbours gives the lag to a fraction of a
// sample (a noise-free 2.56 s sine over 17.9 s at 10 ms: within 1 ms).
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::tools {

/// A period estimate: the period, or why there is none.
struct PeriodEstimate {
  std::optional<double> period;  ///< s
  double correlation = 0.0;      ///< r at the period (1: the signal repeats exactly)
  std::string why;               ///< reason when there is no period
};

struct PeriodOptions {
  double minPeriod = 0.5;           ///< s, shortest period looked for
  std::optional<double> maxPeriod;  ///< s, longest; default half the span
  double prominence = 0.2;          ///< rise of r above its lowest earlier value
  double spacingTolerance = 0.01;   ///< allowed relative deviation of a time step
};

namespace detail {

/// A time for messages: "%.4g s".
[[nodiscard]] inline std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g s", v);
  return buf;
}

/// Normalised biased autocorrelation of mean-removed x at lags 0..maxLag.
[[nodiscard]] inline std::vector<double> autocorrelation(const std::vector<double>& x,
                                                         std::size_t maxLag) {
  double mean = 0.0;
  for (const double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - mean;
  std::vector<double> r(maxLag + 1, 0.0);
  for (std::size_t k = 0; k <= maxLag && k < y.size(); ++k)
    for (std::size_t i = 0; i + k < y.size(); ++i) r[k] += y[i] * y[i + k];
  const double r0 = r[0];
  for (double& v : r) v = r0 > 0 ? v / r0 : 0.0;
  return r;
}

/// Index of the accepted peak of r in [kmin, kmax], or 0 for none.
[[nodiscard]] inline std::size_t highestPeak(const std::vector<double>& r, std::size_t kmin,
                                             std::size_t kmax, double prominence) {
  std::size_t best = 0;
  double lowest = r[0];
  for (std::size_t k = 1; k <= kmax; ++k) {
    lowest = std::min(lowest, r[k]);
    if (k < kmin || !(r[k] > r[k - 1] && r[k] >= r[k + 1])) continue;
    if (r[k] > 0 && r[k] - lowest >= prominence && (best == 0 || r[k] > r[best])) best = k;
  }
  return best;
}

/// The lag of a peak at k refined by a parabola through k - 1, k, k + 1.
[[nodiscard]] inline double refinedLag(const std::vector<double>& r, std::size_t k) {
  const double a = r[k - 1], b = r[k], c = r[k + 1];
  const double curvature = a - 2 * b + c;
  return static_cast<double>(k) + (curvature < 0 ? 0.5 * (a - c) / curvature : 0.0);
}

}  // namespace detail

/// The dominant period of x sampled at times t (s, evenly spaced; see the
/// file comment). No estimate, with the reason, for fewer than 3 samples, a
/// constant signal, a span shorter than twice minPeriod, or no peak (e.g. a
/// signal shorter than one period). Throws std::invalid_argument when t and
/// x differ in length or t is not evenly spaced.
[[nodiscard]] inline PeriodEstimate dominantPeriod(const std::vector<double>& t,
                                                   const std::vector<double>& x,
                                                   const PeriodOptions& o = {}) {
  if (t.size() != x.size())
    throwInvalidArgument("dominantPeriod", "t has ", t.size(), " samples, x ", x.size());
  PeriodEstimate e;
  if (t.size() < 3) {
    e.why = concat("only ", t.size(), " samples");
    return e;
  }
  const double span = t.back() - t.front();
  const double dt = span / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(std::abs(t[i] - t[i - 1] - dt) <= o.spacingTolerance * dt))
      throwInvalidArgument("dominantPeriod", "samples are not evenly spaced: t[", i - 1,
                           "] = ", detail::seconds(t[i - 1]), ", t[", i,
                           "] = ", detail::seconds(t[i]), ", mean step ", detail::seconds(dt));
  const double maxPeriod = o.maxPeriod.value_or(span / 2);
  if (maxPeriod < o.minPeriod) {
    e.why = concat("the signal spans ", detail::seconds(span),
                   ", too short to hold twice a period of at least ", detail::seconds(o.minPeriod));
    return e;
  }
  const auto kmin = static_cast<std::size_t>(std::max(1.0, std::ceil(o.minPeriod / dt - 1e-9)));
  const auto kmax =
      std::min(static_cast<std::size_t>(std::floor(maxPeriod / dt + 1e-9)), t.size() - 2);
  const std::vector<double> r = detail::autocorrelation(x, kmax + 1);
  if (r[0] == 0.0) {
    e.why = "the signal is constant";
    return e;
  }
  const std::size_t k = kmin <= kmax ? detail::highestPeak(r, kmin, kmax, o.prominence) : 0;
  if (k == 0) {
    e.why = concat("no autocorrelation peak between ", detail::seconds(o.minPeriod), " and ",
                   detail::seconds(maxPeriod), " (nothing repeats within the signal)");
    return e;
  }
  e.period = detail::refinedLag(r, k) * dt;
  e.correlation = r[k];
  return e;
}

}  // namespace aegsbfn::tools
