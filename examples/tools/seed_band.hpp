// seed_band.hpp - SeedBand, a per-trial mean and standard deviation over the
// seeds of one method (the curves of the paper's Fig. 9, units vs trial,
// mean +- sd over 20 repetitions), and the small statistics it is built on.
// No paper equation.
//
// Conventions: sd is the sample standard deviation (divisor n - 1), 0 for a
// single value; the median of an even count is the mean of the middle two;
// the moving mean at trial k averages trials max(1, k - w + 1) .. k, so the
// first w - 1 points average fewer trials. Runs are compared row by row
// over the trials all of them have (the shortest run sets the length),
// except that a series marked carried (a run that the stop rule
// run.stop_when_kept ended: its learner is frozen) is first padded with its
// last value to the length of the longest series; so only the unmarked
// short series cut the band.
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::tools {

struct MeanSd {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double sd = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
};

[[nodiscard]] inline MeanSd meanSd(const std::vector<double>& v) {
  MeanSd r;
  r.n = v.size();
  if (v.empty()) return r;
  double sum = 0.0;
  for (const double x : v) sum += x;
  r.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (const double x : v) ss += (x - r.mean) * (x - r.mean);
  r.sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return r;
}

/// Median; NaN for an empty list.
[[nodiscard]] inline double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

/// Trailing moving mean with window w >= 1 (see the file comment).
[[nodiscard]] inline std::vector<double> movingMean(const std::vector<double>& v, std::size_t w) {
  if (w == 0) throw std::invalid_argument("movingMean: window must be >= 1, got 0");
  std::vector<double> out(v.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= w) sum -= v[i - w];
    out[i] = sum / static_cast<double>(std::min(i + 1, w));
  }
  return out;
}

/// Per-trial mean and sd over several equally indexed series.
struct SeedBand {
  std::vector<double> x;  ///< trial numbers
  std::vector<double> mean;
  std::vector<double> sd;
  std::size_t seeds = 0;
  std::size_t truncatedFrom = 0;  ///< longest series length when it was cut, else 0
  std::size_t carried = 0;        ///< carried series padded (shorter than the band), see over()

  /// @param x trial numbers of the longest series; @param series one per seed;
  /// @param carry empty, or one flag per series: true pads that series (when
  /// not empty) with its last value up to x.size() (see the file comment).
  /// Throws std::invalid_argument when carry is neither empty nor as long as
  /// series.
  [[nodiscard]] static SeedBand over(const std::vector<double>& x,
                                     const std::vector<std::vector<double>>& series,
                                     const std::vector<bool>& carry = {}) {
    if (!carry.empty() && carry.size() != series.size())
      throw std::invalid_argument(
          concat("SeedBand::over: ", carry.size(), " carry flags for ", series.size(), " series"));
    SeedBand b;
    b.seeds = series.size();
    if (series.empty()) return b;
    const auto isCarried = [&](std::size_t k) {
      return !carry.empty() && carry[k] && !series[k].empty();
    };
    std::size_t n = x.size(), longest = 0;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const std::size_t len =
          isCarried(k) ? std::max(x.size(), series[k].size()) : series[k].size();
      n = std::min(n, len);
      longest = std::max(longest, len);
    }
    if (n < longest) b.truncatedFrom = longest;
    for (std::size_t k = 0; k < series.size(); ++k)
      b.carried += isCarried(k) && series[k].size() < n;
    std::vector<double> column(series.size());
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < series.size(); ++k)
        column[k] = i < series[k].size() ? series[k][i] : series[k].back();
      const MeanSd m = meanSd(column);
      b.x.push_back(x[i]);
      b.mean.push_back(m.mean);
      b.sd.push_back(m.sd);
    }
    return b;
  }
};

}  // namespace aegsbfn::tools
