// The stamping trial's figures: the period estimator on synthetic signals of
// known period (and on signals too short to hold one), the steps CSV reader
// on good and bad files, the p(t), hip-roll and clearance SVGs checked
// against their input, and aegsbfn-plot --steps end to end (the periods on
// stdout; bad input fails naming the file and writes nothing).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "period.hpp"
#include "stamping_figures.hpp"
#include "steps_log.hpp"
#include "test_types.hpp"
#include "tools_test_support.hpp"
#include "xml_checker.hpp"

using namespace aegsbfn::tools;
using aegsbfn::test::quoted;
using aegsbfn::test::readFile;
using aegsbfn::test::runCommand;
using aegsbfn::test::ScratchDir;
using aegsbfn::test::writeFile;
using aegsbfn::test::XmlChecker;
using aegsbfn::test::XmlElement;
using Catch::Matchers::Contains;

namespace {

constexpr double kPi = std::numbers::pi;

/// n samples every dt from 0 of a sin(2 pi t / period + phase) + noise.
void sine(std::size_t n, double dt, double period, double phase, double noise, std::uint64_t seed,
          std::vector<double>& t, std::vector<double>& x) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  t.clear();
  x.clear();
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back(static_cast<double>(i) * dt);
    x.push_back(std::sin(2 * kPi * t.back() / period + phase) + noise * gauss(rng));
  }
}

/// A steps CSV of n rows every 10 ms: p = 40 mm sin(2 pi t / 2.56 s), p_ideal
/// = 45 mm sin(...), hip roll 15 deg sin(...) (ideal 12 deg), clearance
/// 20 mm |sin(...)|.
std::string stepsCsv(std::size_t n) {
  std::ostringstream s;
  s << "t,p,p_ideal,r_hip_roll,r_hip_roll_ideal,trunk_roll,idle_clearance,reward\n";
  s.precision(10);
  for (std::size_t i = 1; i <= n; ++i) {
    const double t = 0.01 * static_cast<double>(i);
    const double w = std::sin(2 * kPi * t / 2.56);
    s << t << ',' << 0.040 * w << ',' << 0.045 * w << ',' << 15 * kPi / 180 * w << ','
      << 12 * kPi / 180 * w << ",0," << 0.020 * std::abs(w) << ",-0.1\n";
  }
  return s.str();
}

std::vector<const XmlElement*> polylines(const XmlElement& svg, const std::string& label) {
  std::vector<const XmlElement*> out;
  for (const XmlElement* p : svg.all("polyline"))
    if (const auto* s = p->attribute("data-series"); s && *s == label) out.push_back(p);
  return out;
}

std::size_t pointCount(const XmlElement& polyline) {
  std::istringstream in(*polyline.attribute("points"));
  std::size_t n = 0;
  for (std::string pair; in >> pair;) ++n;
  return n;
}

/// The y-axis tick values (right-aligned tick labels).
std::vector<double> yTicks(const XmlElement& svg) {
  std::vector<double> v;
  for (const XmlElement* g : svg.all("g"))
    if (const auto* c = g->attribute("class"); c && *c == "tick-labels")
      for (const XmlElement* t : g->all("text"))
        if (const auto* a = t->attribute("text-anchor"); a && *a == "end")
          v.push_back(std::stod(t->text));
  return v;
}

/// The y ticks lie within [lo, hi] widened by 10 % and cover most of it.
void checkYRange(const XmlElement& svg, double lo, double hi) {
  const auto ticks = yTicks(svg);
  REQUIRE(ticks.size() >= 3);
  const double pad = 0.1 * (hi - lo);
  CHECK(ticks.front() >= lo - pad);
  CHECK(ticks.back() <= hi + pad);
  CHECK(ticks.back() - ticks.front() >= 0.6 * (hi - lo));
}

std::string noteOf(const XmlElement& svg) {
  for (const XmlElement* t : svg.all("text"))
    if (const auto* c = t->attribute("class"); c && *c == "note") return t->text;
  return "";
}

}  // namespace

TEST_CASE("dominantPeriod finds the period of a noisy sine and none in a signal too short",
          "[tools][period]") {
  const std::uint64_t seed = aegsbfn::test::testSeed(20240611);
  std::vector<double> t, x;
  for (const double period : {2.56, 0.8, 1.5}) {
    for (const double phase : {0.0, 1.1, 2.9}) {
      INFO("period " << period << " s, phase " << phase << ", seed " << seed);
      sine(1790, 0.01, period, phase, 0.2, seed, t, x);
      const PeriodEstimate e = dominantPeriod(t, x);
      REQUIRE(e.period);
      CHECK(*e.period == Approx(period).margin(0.05));
      CHECK(e.correlation > 0.4);
      CHECK(e.why.empty());
    }
  }
  sine(1790, 0.01, 2.56, 0.0, 0.0, seed, t, x);
  CHECK(*dominantPeriod(t, x).period == Approx(2.56).margin(0.01));

  // Shorter than one period: 3 s of a 4 s sine, 2 s of a 2.5 s one.
  for (const auto& [n, period] : {std::pair<std::size_t, double>{301, 4.0}, {201, 2.5}}) {
    for (const double phase : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
      INFO("period " << period << " s, phase " << phase);
      sine(n, 0.01, period, phase, 0.1, seed, t, x);
      const PeriodEstimate e = dominantPeriod(t, x);
      CHECK_FALSE(e.period);
      CHECK_THAT(e.why, Contains("no autocorrelation peak between 0.5 s and ") &&
                            Contains("(nothing repeats within the signal)"));
    }
  }
  sine(90, 0.01, 1.0, 0.0, 0.0, seed, t, x);
  const PeriodEstimate tooShort = dominantPeriod(t, x);
  CHECK_FALSE(tooShort.period);
  CHECK_THAT(tooShort.why, Contains("spans 0.89 s, too short") && Contains("0.5 s"));
  // The range: below 2 s a 2.56 s sine has no period; from 3 s on its
  // strongest repetition is at two periods.
  sine(1790, 0.01, 2.56, 0.0, 0.3, seed, t, x);
  PeriodOptions o;
  o.maxPeriod = 2.0;
  CHECK_THAT(dominantPeriod(t, x, o).why, Contains("between 0.5 s and 2 s"));
  o.maxPeriod.reset();
  o.minPeriod = 3.0;
  CHECK(*dominantPeriod(t, x, o).period == Approx(5.12).margin(0.08));

  CHECK_THAT(dominantPeriod({0, 1}, {0, 1}).why, Contains("only 2 samples"));
  CHECK_THAT(dominantPeriod({0, 1, 2, 3}, {5, 5, 5, 5}).why, Contains("constant"));
  CHECK_THROWS_WITH(dominantPeriod({0, 1, 2}, {1, 2}), Contains("t has 3 samples, x 2"));
  CHECK_THROWS_WITH(dominantPeriod({0, 0.1, 0.3, 0.4}, {1, 2, 3, 4}),
                    Contains("not evenly spaced") && Contains("t[1] = 0.1 s"));
}

TEST_CASE("StepsLog reads a steps CSV and fails naming the file on bad input", "[tools][steps]") {
  ScratchDir dir("steps-log");
  const auto file = dir.path() / "steps-trial-00007.csv";
  writeFile(file, stepsCsv(50));
  const StepsLog log(file.string());
  REQUIRE(log.rows() == 50);
  CHECK(log.time()[9] == Approx(0.10));
  CHECK(log.p()[9] == Approx(0.040 * std::sin(2 * kPi * 0.10 / 2.56)));
  CHECK(log.hipRollIdeal()[9] == Approx(12 * kPi / 180 * std::sin(2 * kPi * 0.10 / 2.56)));
  CHECK(log.clearance()[9] == Approx(0.020 * std::sin(2 * kPi * 0.10 / 2.56)));

  writeFile(file, "t,p,r_hip_roll,r_hip_roll_ideal,idle_clearance\n0.01,0,0,0,0\n");
  CHECK_THROWS_WITH(StepsLog(file.string()),
                    Contains(file.string() + ":1: expected a column 'p_ideal'"));
  writeFile(file, "");
  CHECK_THROWS_WITH(StepsLog(file.string()), Contains(file.string() + ": no header row"));
  writeFile(file, stepsCsv(0));
  CHECK_THROWS_WITH(StepsLog(file.string()), Contains(file.string() + ": no data rows"));
  std::string backwards = stepsCsv(3);
  backwards.replace(backwards.rfind("0.03,"), 5, "0.01,");
  writeFile(file, backwards);
  CHECK_THROWS_WITH(StepsLog(file.string()), Contains(file.string() + ":4: column 't'"));
  CHECK_THROWS_WITH(StepsLog((dir.path() / "none.csv").string()), Contains("cannot open"));
}

TEST_CASE("Stamping trial figures: p, hip roll and clearance drawn from the steps CSV",
          "[tools][steps][figures]") {
  ScratchDir dir("steps-figures");
  const auto file = dir.path() / "steps-trial-00986.csv";
  writeFile(file, stepsCsv(1790));
  const StepsLog log(file.string());
  const FigureOptions fo;
  const LateralPeriods lp = lateralPeriods(log, fo);
  REQUIRE(lp.p.period);
  CHECK(*lp.p.period == Approx(2.56).margin(0.02));
  CHECK(*lp.pIdeal.period == Approx(*lp.p.period));

  const auto lateral = XmlChecker::parse(lateralFigure(log, lp, fo).render());
  CHECK_THAT(lateral->all("title")[0]->text, Contains("steps-trial-00986.csv"));
  for (const char* label : {"p (policy)", "p_ideal (template)"}) {
    const auto lines = polylines(*lateral, label);
    REQUIRE(lines.size() == 1);
    CHECK(pointCount(*lines[0]) == 1790);
  }
  checkYRange(*lateral, -45, 45);  // mm
  CHECK_THAT(noteOf(*lateral),
             Contains("dominant period of p 2.5") && Contains("template gait cycle 2.562 s"));

  const auto hip = XmlChecker::parse(hipRollFigure(log, fo).render());
  REQUIRE(polylines(*hip, "r_hip_roll (measured)").size() == 1);
  REQUIRE(polylines(*hip, "r_hip_roll_ideal (template)").size() == 1);
  checkYRange(*hip, -15, 15);  // deg

  const auto clear = XmlChecker::parse(clearanceFigure(log, fo).render());
  REQUIRE(polylines(*clear, "idle_clearance").size() == 1);
  CHECK(pointCount(*polylines(*clear, "idle_clearance")[0]) == 1790);
  checkYRange(*clear, 0, 20);  // mm
  CHECK_THAT(noteOf(*clear), Contains("peak 20.0 mm at t = "));

  std::string uneven = stepsCsv(5);
  uneven.replace(uneven.find("\n0.03,"), 6, "\n0.035,");
  writeFile(file, uneven);
  CHECK_THROWS_WITH(lateralPeriods(StepsLog(file.string()), fo),
                    Contains(file.string() + ": column 't': dominantPeriod: samples are not "
                                             "evenly spaced"));

  FigureOptions thin;
  thin.maxPoints = 100;  // rows 0, 19, .., 1786 (every ceil(1789 / 99) = 19th) and the last
  const auto few = XmlChecker::parse(lateralFigure(log, lp, thin).render());
  CHECK(pointCount(*polylines(*few, "p (policy)")[0]) == 96);
}

TEST_CASE("aegsbfn-plot --steps writes the three figures and prints the period of p",
          "[tools][steps][programs]") {
  ScratchDir dir("plot-steps");
  const auto good = dir.path() / "in" / "steps-trial-00001.csv";
  writeFile(good, stepsCsv(1790));
  const auto figs = dir.path() / "figs";
  const auto r = runCommand(
      std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(figs) + " --steps " + quoted(good),
      dir.path());
  INFO(r.output);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.output, Contains("steps-trial-00001.csv: dominant period of p 2.5") &&
                           Contains("3 figure(s) written"));
  for (const char* name : {"lateral-steps-trial-00001.svg", "hip-roll-steps-trial-00001.svg",
                           "clearance-steps-trial-00001.svg"}) {
    INFO(name);
    REQUIRE_NOTHROW(XmlChecker::parse(readFile(figs / name)));
  }

  // Too short for a period: reported, the figures still drawn.
  const auto shortFile = dir.path() / "in" / "steps-trial-00002.csv";
  writeFile(shortFile, stepsCsv(60));
  const auto s = runCommand(
      std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(figs) + " --steps " + quoted(shortFile),
      dir.path());
  CHECK(s.exitCode == 0);
  CHECK_THAT(s.output, Contains("dominant period of p none (the signal spans 0.59 s, too short"));

  // Bad input: a missing column, an empty file, two files of one name.
  const auto bad = dir.path() / "in" / "steps-trial-00003.csv";
  const auto empty = dir.path() / "in" / "steps-trial-00004.csv";
  const auto twin = dir.path() / "other" / "steps-trial-00001.csv";
  writeFile(bad, "t,p,p_ideal,r_hip_roll,idle_clearance\n0.01,0,0,0,0\n");
  writeFile(empty, "");
  writeFile(twin, stepsCsv(200));
  const auto none = dir.path() / "none";
  for (const auto& [args, message] :
       {std::pair<std::string, std::string>{
            " --steps " + quoted(good) + " --steps " + quoted(bad),
            bad.string() + ":1: expected a column 'r_hip_roll_ideal'"},
        {" --steps " + quoted(empty), empty.string() + ": no header row"},
        {" --steps " + quoted(good) + " --steps " + quoted(twin),
         "would both write " + (none / "lateral-steps-trial-00001.svg").string()},
        {" --steps " + quoted(good) + " --gait-cycle 0", "--gait-cycle"}}) {
    const auto b =
        runCommand(std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(none) + args, dir.path());
    INFO(b.output);
    CHECK(b.exitCode != 0);
    CHECK_THAT(b.output, Contains(message));
    CHECK_FALSE(std::filesystem::exists(none));
  }
}
