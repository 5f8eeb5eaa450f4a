// examples/stamping/stamping_gait.hpp - the gait template of the stamping
// task (Kanoh & Itoh 2007, §4.2): per 10 ms, which leg supports the robot,
// how high the idle foot is above the floor, and the ideal hip-roll angle
// with the lateral waist position it gives. The template is built from the
// decoded HOAP "ZMP walking" sample (17.902 s; models/hoap1/README.md,
// "Stamping gait template", says what is sourced, derived and approximated)
// by makeStampingGait(); aegsbfn-stamping-gait writes it to
// models/hoap1/stamping_gait.csv, which the task reads (readStampingGait).
//
// Timeline (s): 0-1.35 double support, the waist shifts over the left foot;
// then 12 swings, right foot first, at the decoded swing start/end times
// (rounded to 10 ms), each a half cycle of the 2.562 s gait cycle; from
// 16.47 to the end double support, the waist returns to the centre.
// Idle-foot height: the mean swing profile (21 samples over the swing),
// zero at lift-off and touch-down, scaled to a peak of 20 mm (15 mm for the
// shorter first step). Hip roll: the decoded steady cycle (26 samples),
// both legs equal, positive moving the feet to the robot's left of the
// waist (the waist to the right); the lateral waist position relative to
// the feet' midpoint is y = -L sin(roll), L the hip-to-ankle distance of
// the crouch.
//
// Thread safety: pure functions and plain values.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"

namespace aegsbfn::examples {

/// Which feet carry the robot at one template instant.
enum class Support { Double, Left, Right };

[[nodiscard]] constexpr const char* toString(Support s) noexcept {
  switch (s) {
    case Support::Double:
      return "double";
    case Support::Left:
      return "left";
    case Support::Right:
      return "right";
  }
  return "unknown";
}

/// One template row (one control instant).
struct GaitSample {
  double t = 0.0;  ///< s from the trial's start
  Support support = Support::Double;
  double idleHeight = 0.0;  ///< m, the idle foot's sole above the floor (0 in double support)
  double hipRoll = 0.0;     ///< rad, the ideal hip roll of both legs
  double waistY = 0.0;      ///< m, the ideal lateral waist position (left > 0)
  int step = 0;             ///< 1-12 during a swing and the double support after it; 0 before
};

/// Parameters of makeStampingGait (the defaults make models/hoap1/stamping_gait.csv).
struct StampingGaitParams {
  double dt = 0.01;              ///< s between rows
  double duration = 17.9;        ///< s, the trial length
  double peakLift = 0.020;       ///< m, idle-foot peak of the steady steps
  double firstPeakLift = 0.015;  ///< m, of the first (shorter) step
  /// m, hip-to-ankle distance of the ready crouch (HOAP-1, knee 45.6 deg):
  /// sqrt(0.097^2 + 0.100^2 + 2 0.097 0.100 cos 45.6 deg).
  double legLength = 0.1816;
};

/// The decoded data the template is built from (see the README section).
struct StampingGaitData {
  /// Swing start and end times, s (decoded event timeline, rounded to 10 ms).
  static constexpr std::array<double, 24> swings{
      1.35, 2.29,  2.34,  3.60,  3.64,  4.90,  4.93,  6.18,  6.21,  7.46,  7.49,  8.74,
      8.77, 10.02, 10.05, 11.30, 11.33, 12.58, 12.61, 13.86, 13.89, 15.14, 15.18, 16.47};
  /// Mean swing-foot height, mm, at swing phase 0, 0.05, ..., 1.
  static constexpr std::array<double, 21> lift{1.0,  4.7,  6.8,  8.2,  11.0, 15.1, 17.5,
                                               19.2, 20.2, 20.4, 19.9, 19.1, 18.2, 17.2,
                                               16.2, 15.1, 13.7, 11.7, 8.9,  5.2,  1.0};
  /// Hip roll, deg, over one steady cycle every 0.1 s from 15 ms after a
  /// right lift-off (the last sample is 0.062 s before the next cycle).
  static constexpr std::array<double, 26> roll{
      9.8,  5.2,  -1.6, -6.6, -9.8, -11.8, -12.9, -13.6, -13.8, -13.8, -13.3, -12.4, -10.7,
      -7.8, -2.8, 4.1,  8.8,  11.9, 13.8,  14.9,  15.4,  15.7,  15.6,  15.0,  13.8,  11.7};
  static constexpr double cycle = 2.562;       ///< s, two steps
  static constexpr double rollOffset = 0.015;  ///< s, first roll sample after the lift-off
};

namespace detail {

/// Catmull-Rom value of samples y at the fractional index x (clamped ends).
template <std::size_t N>
[[nodiscard]] double catmullRom(const std::array<double, N>& y, double x, bool periodic) {
  const auto at = [&](long i) {
    const long n = static_cast<long>(N);
    if (periodic) return y[static_cast<std::size_t>(((i % n) + n) % n)];
    return y[static_cast<std::size_t>(std::clamp(i, 0L, n - 1))];
  };
  const long i = static_cast<long>(std::floor(x));
  const double f = x - double(i);
  const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
  return 0.5 * (2 * p1 + (-p0 + p2) * f + (2 * p0 - 5 * p1 + 4 * p2 - p3) * f * f +
                (-p0 + 3 * p1 - 3 * p2 + p3) * f * f * f);
}

/// Hip roll, rad, at time tau (s) into the steady cycle (from a right lift-off).
[[nodiscard]] inline double cycleRoll(double tau) {
  using D = StampingGaitData;
  const double x = (tau - D::rollOffset) / (D::cycle / double(D::roll.size()));
  return catmullRom(D::roll, x, true) * std::numbers::pi / 180.0;
}

/// Idle-foot height, m, at swing phase s in [0, 1], peak `peak`.
[[nodiscard]] inline double liftAt(double s, double peak) {
  using D = StampingGaitData;
  const double mm = catmullRom(D::lift, std::clamp(s, 0.0, 1.0) * 20.0, false);
  return std::max(0.0, (mm - D::lift.front()) / (20.4 - D::lift.front())) * peak;
}

/// Smooth 0 -> 1 over [0, 1] (zero slope at both ends).
[[nodiscard]] inline double smoothStep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return 0.5 - 0.5 * std::cos(std::numbers::pi * s);
}

}  // namespace detail

/// Builds the template (see the file comment). Throws std::invalid_argument
/// for a non-positive dt, a duration shorter than the last swing, or lifts
/// outside (0, 0.05] m.
[[nodiscard]] inline std::vector<GaitSample> makeStampingGait(const StampingGaitParams& p = {}) {
  using D = StampingGaitData;
  ProblemList problems("makeStampingGait");
  problems.requirePositive("dt", p.dt);
  if (!(p.duration >= D::swings.back()))
    problems.add("duration must be >= ", D::swings.back(), " s, got ", p.duration);
  for (double lift : {p.peakLift, p.firstPeakLift})
    if (!(lift > 0.0 && lift <= 0.05)) problems.add("lifts must be in (0, 0.05] m, got ", lift);
  problems.requirePositive("legLength", p.legLength);
  problems.throwIfAny();

  const double half = D::cycle / 2.0;
  // The first step is shorter: it covers only the end of its half cycle,
  // from the roll's plateau over the left foot (0.8 s into the cycle).
  const double firstStart = 0.8;
  const double startRoll = detail::cycleRoll(firstStart);
  const double endRoll = detail::cycleRoll(2.0 * half);
  const auto n = static_cast<std::size_t>(std::llround(p.duration / p.dt));
  std::vector<GaitSample> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    GaitSample& g = rows[k];
    g.t = double(k) * p.dt;
    const double t = g.t + 1e-9;  // rows on an event belong to the phase it starts
    if (t < D::swings.front()) {
      g.hipRoll = startRoll * detail::smoothStep(t / D::swings.front());
    } else if (t >= D::swings.back()) {
      const double s = (t - D::swings.back()) / (p.duration - D::swings.back());
      g.hipRoll = endRoll * (1.0 - detail::smoothStep(s / 0.8));
      g.step = 12;
    } else {
      int i = 0;
      while (i + 1 < 12 && t >= D::swings[2 * std::size_t(i + 1)]) ++i;
      g.step = i + 1;
      const double s0 = D::swings[2 * std::size_t(i)], s1 = D::swings[2 * std::size_t(i) + 1];
      const double next = i + 1 < 12 ? D::swings[2 * std::size_t(i + 1)] : D::swings.back();
      const bool right = i % 2 == 0;  // right foot first
      if (t < s1) {
        g.support = right ? Support::Left : Support::Right;
        g.idleHeight = detail::liftAt((t - s0) / (s1 - s0), i == 0 ? p.firstPeakLift : p.peakLift);
      }
      // Phase within this step's half cycle: swing start -> next swing start.
      const double sigma = (t - s0) / (next - s0);
      double tau = (right ? 0.0 : half) + sigma * half;
      if (i == 0) tau = firstStart + sigma * (half - firstStart);
      g.hipRoll = detail::cycleRoll(tau);
    }
    g.waistY = -p.legLength * std::sin(g.hipRoll);
  }
  return rows;
}

/// The CSV header of a template file.
inline constexpr const char* kGaitHeader =
    "t,support,idle_height,hip_roll_ideal,waist_y_ideal,step";

/// Writes the template as CSV (t s, support double/left/right, idle_height
/// m, hip_roll_ideal rad, waist_y_ideal m, step).
inline void writeStampingGait(std::ostream& out, const std::vector<GaitSample>& rows) {
  out << kGaitHeader << '\n';
  char buf[160];
  for (const GaitSample& g : rows) {
    std::snprintf(buf, sizeof buf, "%.2f,%s,%.6f,%.6f,%.6f,%d\n", g.t, toString(g.support),
                  g.idleHeight, g.hipRoll, g.waistY, g.step);
    out << buf;
  }
}

/// Reads a template CSV. Throws std::runtime_error naming the file and the
/// line for a missing file, a wrong header, a bad field, rows not 10 ms
/// apart from 0, or an idle height in double support.
[[nodiscard]] inline std::vector<GaitSample> readStampingGait(const std::string& path,
                                                              double dt = 0.01) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("readStampingGait: cannot open '" + path + "'");
  std::string line;
  const auto fail = [&](std::size_t no, const std::string& what) -> void {
    throw std::runtime_error("readStampingGait: " + path + ":" + std::to_string(no) + ": " + what);
  };
  if (!std::getline(in, line) || line != kGaitHeader)
    fail(1, std::string("expected the header '") + kGaitHeader + "'");
  std::vector<GaitSample> rows;
  std::size_t no = 1;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string f[6];
    for (auto& x : f) std::getline(ss, x, ',');
    GaitSample g;
    try {
      std::size_t used = 0;
      g.t = std::stod(f[0], &used);
      g.idleHeight = std::stod(f[2]);
      g.hipRoll = std::stod(f[3]);
      g.waistY = std::stod(f[4]);
      g.step = std::stoi(f[5]);
    } catch (const std::exception&) {
      fail(no, "expected 6 numeric fields (support as text), got '" + line + "'");
    }
    if (f[1] == "double")
      g.support = Support::Double;
    else if (f[1] == "left")
      g.support = Support::Left;
    else if (f[1] == "right")
      g.support = Support::Right;
    else
      fail(no, "support must be double, left or right, got '" + f[1] + "'");
    if (std::abs(g.t - double(rows.size()) * dt) > 1e-6)
      fail(no, "expected t = " + std::to_string(double(rows.size()) * dt) + ", got " + f[0]);
    if (g.support == Support::Double && g.idleHeight != 0.0)
      fail(no, "idle_height must be 0 in double support, got " + f[2]);
    if (!(g.idleHeight >= 0.0 && g.idleHeight < 0.1 && std::abs(g.hipRoll) < 0.6 &&
          std::abs(g.waistY) < 0.1))
      fail(no, "idle_height in [0, 0.1) m, |hip_roll| < 0.6 rad, |waist_y| < 0.1 m expected");
    rows.push_back(g);
  }
  if (rows.empty()) fail(no, "no rows");
  return rows;
}

/// The gait phase of every template row, rad (the task's optional phase
/// observation): it advances by pi from one swing start (the first row of
/// step k) to the next, so a right swing starts at a multiple of 2 pi, and
/// runs on at the mean half cycle of the swings (the first, shorter one
/// left out) before the first swing start and after the last. Throws
/// std::invalid_argument for a template with fewer than three swings.
[[nodiscard]] inline std::vector<double> gaitPhases(const std::vector<GaitSample>& rows) {
  std::vector<double> starts;  // s, the first row of each step
  for (const GaitSample& g : rows)
    if (g.step == int(starts.size()) + 1) starts.push_back(g.t);
  if (starts.size() < 3)
    throwInvalidArgument("gaitPhases", "the template has ", starts.size(),
                         " swings; the phase needs at least 3");
  const double half = (starts.back() - starts[1]) / double(starts.size() - 2);
  std::vector<double> phase(rows.size());
  std::size_t k = 0;  // starts[k] <= t < starts[k + 1]
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = rows[i].t;
    while (k + 1 < starts.size() && t >= starts[k + 1]) ++k;
    const double span = t < starts[0] || k + 1 == starts.size() ? half : starts[k + 1] - starts[k];
    phase[i] = std::numbers::pi * (double(k) + (t - starts[k]) / span);
  }
  return phase;
}

}  // namespace aegsbfn::examples
