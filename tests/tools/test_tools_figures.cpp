// SVG writer, stick-figure kinematics and figure builders: the SVG is parsed
// by a strict XML checker and its series counted; stick-figure points are
// checked against hand-computed postures and segment lengths.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "figures.hpp"
#include "run_folder.hpp"
#include "stick_figure.hpp"
#include "svg_plot.hpp"
#include "test_types.hpp"
#include "tools_test_support.hpp"
#include "xml_checker.hpp"

using namespace aegsbfn::tools;
using aegsbfn::test::fixtureRuns;
using aegsbfn::test::XmlChecker;
using aegsbfn::test::XmlElement;
using Catch::Matchers::Contains;

namespace {

/// Number of "x,y" pairs in a points attribute.
std::size_t pointCount(const std::string& points) {
  std::istringstream in(points);
  std::size_t n = 0;
  for (std::string pair; in >> pair;) {
    const auto comma = pair.find(',');
    REQUIRE(comma != std::string::npos);
    std::stod(pair.substr(0, comma));
    std::stod(pair.substr(comma + 1));
    ++n;
  }
  return n;
}

/// The polylines of a series label.
std::vector<const XmlElement*> seriesOf(const XmlElement& svg, const std::string& label) {
  std::vector<const XmlElement*> out;
  for (const XmlElement* p : svg.all("polyline"))
    if (const auto* s = p->attribute("data-series"); s && *s == label) out.push_back(p);
  return out;
}

std::string legendText(const XmlElement& svg) {
  std::string all;
  for (const XmlElement* g : svg.all("g"))
    if (const auto* c = g->attribute("class"); c && *c == "legend")
      for (const XmlElement* t : g->all("text")) all += t->text + "|";
  return all;
}

/// Checks the parts every figure must have and returns the parsed tree.
std::unique_ptr<XmlElement> checkedSvg(const std::string& text) {
  std::unique_ptr<XmlElement> svg;
  REQUIRE_NOTHROW(svg = XmlChecker::parse(text));
  CHECK(svg->name == "svg");
  REQUIRE(svg->attribute("viewBox"));
  CHECK(svg->attribute("xmlns"));
  const auto titles = svg->all("title");
  REQUIRE(titles.size() == 1);
  CHECK_FALSE(titles[0]->text.empty());
  bool xLabel = false, yLabel = false;
  for (const XmlElement* t : svg->all("text")) {
    if (const auto* c = t->attribute("class")) {
      xLabel = xLabel || (*c == "x-label" && t->text.find('(') != std::string::npos) ||
               (*c == "x-label" && t->text == "trial");
      yLabel = yLabel || (*c == "y-label" && t->text.find('(') != std::string::npos);
    }
  }
  CHECK(xLabel);
  CHECK(yLabel);
  return svg;
}

}  // namespace

TEST_CASE("XmlChecker accepts well-formed XML and rejects the usual mistakes", "[tools][xml]") {
  const auto doc = XmlChecker::parse(
      "<?xml version=\"1.0\"?>\n<!-- c --><a x='1' y=\"&amp;&#38;\"><b/>t&lt;<c></c></a>\n");
  CHECK(doc->name == "a");
  CHECK(*doc->attribute("y") == "&?");
  CHECK(doc->children.size() == 2);
  CHECK(doc->text == "t<");
  CHECK_THROWS_WITH(XmlChecker::parse("<a><b></a></b>"), Contains("closes"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a x=\"1\" x=\"2\"/>"), Contains("repeated"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a>&</a>"), Contains("&"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a x=\"<\"/>"), Contains("'<'"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a/><b/>"), Contains("after the root"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a>"), Contains("not closed"));
  CHECK_THROWS_WITH(XmlChecker::parse("<a x=1/>"), Contains("quoted"));
}

TEST_CASE("SvgPlot writes valid SVG with series, bands, legend and escaped text", "[tools][svg]") {
  SvgPlot::Options o;
  o.title = "A & B <test>";
  o.xLabel = "trial";
  o.yLabel = "units (count)";
  SvgPlot plot(o);
  SvgSeries s;
  s.label = "AE-GSBFN";
  s.x = {1, 2, 3, 4};
  s.y = {1, 2, 2, 3};
  s.lower = {0.5, 1.5, 1.5, 2.5};
  s.upper = {1.5, 2.5, 2.5, 3.5};
  plot.add(s);
  s.label = "A \"quoted\"";
  s.lower.clear();
  s.upper.clear();
  plot.add(s);
  plot.addHorizontalLine(2.0, "ref < 2");
  const auto svg = checkedSvg(plot.render());
  CHECK(svg->all("title")[0]->text == "A & B <test>");
  REQUIRE(seriesOf(*svg, "AE-GSBFN").size() == 1);
  CHECK(pointCount(*seriesOf(*svg, "AE-GSBFN")[0]->attribute("points")) == 4);
  CHECK(seriesOf(*svg, "A \"quoted\"").size() == 1);
  CHECK(svg->all("path").size() == 1);  // one band
  CHECK_THAT(legendText(*svg), Contains("AE-GSBFN|") && Contains("A \"quoted\"|"));

  SvgSeries bad;
  bad.x = {1, 2};
  bad.y = {1};
  CHECK_THROWS_WITH(plot.add(bad), Contains("x has 2 points, y 1"));
  bad.y = {1, std::nan("")};
  CHECK_THROWS_WITH(plot.add(bad), Contains("not finite"));
  SvgPlot::Options noLabel;
  noLabel.title = "t";
  CHECK_THROWS_WITH(SvgPlot(noLabel), Contains("axis labels"));
}

TEST_CASE("StickFigure places the segments of known postures", "[tools][stick]") {
  const StickFigure::Geometry g;
  const double deg = std::numbers::pi / 180;
  // Standing straight, hip at its standing height 0.237 m.
  const StickFigure up = StickFigure::pose(g, 0, 0, 0, 0, {0.0, 0.237});
  const double expected[6][2] = {{0.0575, 0.0}, {-0.0375, 0.0}, {0.0, 0.040},
                                 {0.0, 0.140},  {0.0, 0.237},   {0.0, 0.4805}};
  for (int i = 0; i < 6; ++i) {
    CHECK(up.points[i].x == Approx(expected[i][0]).margin(1e-12));
    CHECK(up.points[i].z == Approx(expected[i][1]).margin(1e-12));
  }
  // Seated start (hip -90, knee 110, ankle -20 deg, trunk upright): the knee
  // is 0.100 sin 20 deg ahead of the ankle, the hip 0.097 behind the knee.
  const StickFigure seat = StickFigure::pose(g, -90 * deg, 110 * deg, -20 * deg, 0, {0, 0});
  const auto& p = seat.points;
  CHECK(p[3].x - p[2].x == Approx(0.100 * std::sin(20 * deg)));
  CHECK(p[3].z - p[2].z == Approx(0.100 * std::cos(20 * deg)));
  CHECK(p[4].x - p[3].x == Approx(-0.097));
  CHECK(p[4].z - p[3].z == Approx(0.0).margin(1e-12));
  CHECK(p[0].z == Approx(p[1].z));  // foot flat
  CHECK(p[5].x == Approx(0.0).margin(1e-12));

  // Any posture keeps the segment lengths.
  const std::uint64_t seed = aegsbfn::test::testSeed(20240605);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  const auto dist = [](StickFigure::Point a, StickFigure::Point b) {
    return std::hypot(a.x - b.x, a.z - b.z);
  };
  for (int k = 0; k < 50; ++k) {
    const StickFigure f =
        StickFigure::pose(g, angle(rng), angle(rng), angle(rng), angle(rng), {angle(rng), 0.2});
    CHECK(dist(f.points[2], f.points[3]) == Approx(g.shank));
    CHECK(dist(f.points[3], f.points[4]) == Approx(g.thigh));
    CHECK(dist(f.points[4], f.points[5]) == Approx(g.trunk));
    CHECK(dist(f.points[0], f.points[1]) == Approx(g.heel + g.toe));
  }
}

TEST_CASE("StickFigure reads trajectory rows, with and without base columns", "[tools][stick]") {
  const Trajectory t(
      (fixtureRuns() / "standup" / "ae" / "seed-000" / "trajectory-trial-00025.csv").string());
  REQUIRE(t.rows() == 21);
  CHECK(t.rowAt(1.04) == 10);
  const StickFigure::Geometry g;
  // Row 0 is the seated posture with the hip at base_x, base_z.
  const StickFigure f = StickFigure::fromRow(t, 0, g);
  CHECK(f.points[4].x == Approx(t.column("base_x")[0]));
  CHECK(f.points[4].z == Approx(t.column("base_z")[0]));
  // The fixture placed the ankle at (0, 0.040); the drawing agrees.
  CHECK(f.points[2].x == Approx(0.0).margin(1e-5));
  CHECK(f.points[2].z == Approx(0.040).margin(1e-5));

  aegsbfn::test::ScratchDir dir("stick");
  const auto file = dir.path() / "urdf-names.csv";
  aegsbfn::test::writeFile(file, "time,r_hip_pitch,r_knee,r_ankle_pitch,l_hip_pitch\n0,0,0,0,9\n");
  const Trajectory u(file.string());
  CHECK(u.resolve("hip_pitch") == "r_hip_pitch");
  const StickFigure s = StickFigure::fromRow(u, 0, g);  // no base: ankle at x = 0, sole on z = 0
  CHECK(s.points[4].z == Approx(0.237));
  CHECK(s.points[2].x == Approx(0.0).margin(1e-12));
  StickFigure::Geometry other;
  other.joints = {"waist", "knee", "ankle_pitch"};
  CHECK_THROWS_WITH(StickFigure::fromRow(u, 0, other),
                    Contains(file.string()) && Contains("'waist'"));
  aegsbfn::test::writeFile(file, "time,x\n0,1\n1,2\n0.5,3\n");
  CHECK_THROWS_WITH(Trajectory(file.string()), Contains(file.string() + ":4: column 'time'"));
}

TEST_CASE("Figure builders draw one series per method with the expected points",
          "[tools][figures]") {
  const auto runs = findRunFolders(fixtureRuns());
  std::vector<const RunFolder*> sel;
  for (const auto& r : runs) sel.push_back(&r);
  FigureOptions fo;
  std::string why;

  for (const char* which : {"actor", "critic"}) {
    const auto plot = unitsFigure(sel, which, fo, why);
    REQUIRE(plot);
    const auto svg = checkedSvg(plot->render());
    for (const char* label : {"AE-GSBFN", "A-GSBFN"}) {
      const auto lines = seriesOf(*svg, label);
      REQUIRE(lines.size() == 1);
      CHECK(pointCount(*lines[0]->attribute("points")) == 30);
    }
    CHECK(svg->all("path").size() == 2);  // two sd bands
    CHECK_THAT(legendText(*svg), Contains("AE-GSBFN|") && Contains("A-GSBFN|"));
  }
  for (const auto& plot :
       {successRateFigure(sel, fo, why), returnFigure(sel, fo, why), lengthFigure(sel, fo, why)}) {
    REQUIRE(plot);
    const auto svg = checkedSvg(plot->render());
    CHECK(seriesOf(*svg, "AE-GSBFN").size() == 1);
    CHECK(seriesOf(*svg, "A-GSBFN").size() == 1);
  }
  // Thinning to at most 8 points: step ceil(29 / 7) = 5, trials 1, 6, .., 26 and the last, 30.
  fo.maxPoints = 8;
  const auto thin = checkedSvg(unitsFigure(sel, "actor", fo, why)->render());
  CHECK(pointCount(*seriesOf(*thin, "AE-GSBFN")[0]->attribute("points")) == 7);
  fo.maxPoints = 2000;

  // Chest height: the AE trial 25 (21 rows) and the A trial 26 (31 rows)
  // succeeded; the A trial 5 (a fall) is left out unless asked for.
  const auto chest = chestHeightFigure(sel, fo, why);
  REQUIRE(chest);
  const auto svg = checkedSvg(chest->render());
  REQUIRE(seriesOf(*svg, "AE-GSBFN").size() == 1);
  REQUIRE(seriesOf(*svg, "A-GSBFN").size() == 1);
  CHECK(pointCount(*seriesOf(*svg, "AE-GSBFN")[0]->attribute("points")) == 21);
  CHECK(pointCount(*seriesOf(*svg, "A-GSBFN")[0]->attribute("points")) == 31);
  fo.allTrajectories = true;
  const auto every = checkedSvg(chestHeightFigure(sel, fo, why)->render());
  CHECK(seriesOf(*every, "A-GSBFN").size() == 2);

  // Without trajectories the figure is skipped with a reason.
  std::vector<const RunFolder*> noTraj{sel[1], sel[2]};
  CHECK_FALSE(chestHeightFigure(noTraj, fo, why));
  CHECK_THAT(why, Contains("no trajectory"));
}

TEST_CASE("Stick-figure snapshots: one polyline of 6 points per time in the recording",
          "[tools][figures]") {
  const Trajectory t(
      (fixtureRuns() / "standup" / "a" / "seed-000" / "trajectory-trial-00026.csv").string());
  std::vector<double> skipped;
  std::string why;
  const auto plot = stickFigure(t, {0, 1.5, 3, 7}, FigureOptions{}, skipped, why);
  REQUIRE(plot);
  CHECK(skipped == std::vector<double>{7});
  const auto svg = checkedSvg(plot->render());
  for (const char* label : {"t = 0.00 s", "t = 1.50 s", "t = 3.00 s"}) {
    const auto lines = seriesOf(*svg, label);
    REQUIRE(lines.size() == 1);
    CHECK(pointCount(*lines[0]->attribute("points")) == 6);
  }
  CHECK_THAT(legendText(*svg), Contains("t = 1.50 s|"));
  CHECK_FALSE(stickFigure(t, {9, 10}, FigureOptions{}, skipped, why));
  CHECK_THAT(why, Contains("no snapshot time"));
}

TEST_CASE("Trajectories in the TrajectoryRecorder format: t column, chest height from the base",
          "[tools][stick][figures]") {
  aegsbfn::test::ScratchDir dir("recorder");
  const auto run = dir.path() / "standup" / "ae" / "seed-007";
  aegsbfn::test::writeFile(run / "monitor.csv",
                           "#{\"t_start\": 0, \"env_id\": \"standup\"}\n"
                           "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n"
                           "-3,1000,1,1,1,4,4,3,0\n");
  const auto file = run / "trajectory-trial-00001.csv";
  aegsbfn::test::writeFile(
      file,
      "t,base_x,base_y,base_z,base_roll,base_pitch,base_yaw,hip_pitch,knee,ankle_pitch,"
      "floor_trunk,floor_thighs,floor_shanks,floor_feet,seat_trunk,seat_thighs,seat_shanks,"
      "seat_feet\n"
      "0,0,0,0.237,0,0,0,0,0,0,0,0,0,1,0,0,0,0\n"
      "0.01,0.02,0,0.2,0,0.3,0,-0.8,0.9,-0.4,0,0,0,1,0,0,0,0\n");
  const Trajectory t(file.string());
  REQUIRE(t.rows() == 2);
  CHECK(t.time()[1] == 0.01);
  const auto h = t.chestHeight();
  CHECK(h[0] == Approx(0.351));
  CHECK(h[1] == Approx(0.2 + 0.027 * std::sin(0.3) + 0.114 * std::cos(0.3)));
  const StickFigure f = StickFigure::fromRow(t, 1, StickFigure::Geometry{});
  CHECK(f.points[4].x == Approx(0.02));
  CHECK(f.points[4].z == Approx(0.2));
  CHECK(f.points[5].x - f.points[4].x == Approx(0.2435 * std::sin(0.3)));  // leaning forward
  // Foot pitch = 0.3 - 0.8 + 0.9 - 0.4 = 0: the sole is level.
  CHECK(f.points[0].z == Approx(f.points[1].z));

  const auto runs = findRunFolders(dir.path());
  std::vector<const RunFolder*> sel{&runs[0]};
  std::string why;
  const auto plot = chestHeightFigure(sel, FigureOptions{}, why);
  REQUIRE(plot);
  const auto svg = checkedSvg(plot->render());
  REQUIRE(seriesOf(*svg, "AE-GSBFN").size() == 1);
  CHECK(pointCount(*seriesOf(*svg, "AE-GSBFN")[0]->attribute("points")) == 2);

  aegsbfn::test::writeFile(file, "t,hip_pitch\n0,0\n");
  CHECK_THROWS_WITH(chestHeightFigure(sel, FigureOptions{}, why),
                    Contains(file.string()) && Contains("'chest_height'"));
}

TEST_CASE("Band figures carry a run stopped by run.stop_when_kept forward and note it",
          "[tools][figures]") {
  // AE: seed 0 learns 10 trials, seed 1 stopped after 4: its units (and its
  // moving mean of success) are carried to trial 10. A: seed 0 learns 10
  // trials, seed 1 has 6 so far without a stop: the A curve stops at 6.
  using aegsbfn::test::writeStopRuleRun;
  aegsbfn::test::ScratchDir dir("band-stopped");
  const std::vector<int> ten{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  writeStopRuleRun(dir.path() / "ae" / "seed-000", "ae", 0, ten, ten, "null");
  writeStopRuleRun(dir.path() / "ae" / "seed-001", "ae", 1, {1, 2, 3, 4}, {1, 2, 3, 4}, "4");
  writeStopRuleRun(dir.path() / "a" / "seed-000", "a", 0, ten, ten, "");
  writeStopRuleRun(dir.path() / "a" / "seed-001", "a", 1, {1, 2, 3, 4, 5, 6}, {1, 2, 3, 4, 5, 6},
                   "");
  const auto runs = findRunFolders(dir.path());
  std::vector<const RunFolder*> sel;
  for (const auto& r : runs) sel.push_back(&r);
  FigureOptions fo;
  std::string why;
  const auto noteOf = [](const XmlElement& svg) {
    for (const XmlElement* t : svg.all("text"))
      if (const auto* c = t->attribute("class"); c && *c == "note") return t->text;
    return std::string();
  };
  for (const auto& plot : {unitsFigure(sel, "actor", fo, why), successRateFigure(sel, fo, why),
                           returnFigure(sel, fo, why), lengthFigure(sel, fo, why)}) {
    REQUIRE(plot);
    const auto svg = checkedSvg(plot->render());
    REQUIRE(seriesOf(*svg, "AE-GSBFN").size() == 1);
    REQUIRE(seriesOf(*svg, "A-GSBFN").size() == 1);
    CHECK(pointCount(*seriesOf(*svg, "AE-GSBFN")[0]->attribute("points")) == 10);
    CHECK(pointCount(*seriesOf(*svg, "A-GSBFN")[0]->attribute("points")) == 6);
    CHECK_THAT(noteOf(*svg),
               Contains("AE-GSBFN 2 seeds, 10 trials (1 run stopped by run.stop_when_kept "
                        "carried forward);") &&
                   Contains("A-GSBFN 2 seeds, 6 trials (cut from 10 to the shortest run)"));
  }
}
