// The programs end to end on the fixture: aegsbfn-aggregate writes the JSON
// and the table with the hand-derived numbers; aegsbfn-plot writes every
// figure as valid SVG with the expected series, skips figures without data
// with a note, and both fail with the file and line on malformed input.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <utility>

#include "json_value.hpp"
#include "tools_test_support.hpp"
#include "xml_checker.hpp"

using aegsbfn::test::fixtureRuns;
using aegsbfn::test::quoted;
using aegsbfn::test::readFile;
using aegsbfn::test::runCommand;
using aegsbfn::test::ScratchDir;
using aegsbfn::test::writeFile;
using aegsbfn::test::XmlChecker;
using aegsbfn::tools::JsonValue;
using Catch::Matchers::Contains;

namespace {

std::size_t polylinesOf(const std::string& svgText, const std::string& label) {
  const auto svg = XmlChecker::parse(svgText);
  std::size_t n = 0;
  for (const auto* p : svg->all("polyline"))
    if (const auto* s = p->attribute("data-series"); s && *s == label) ++n;
  return n;
}

}  // namespace

TEST_CASE("aegsbfn-aggregate on the fixture writes the aggregate JSON and table",
          "[tools][programs]") {
  ScratchDir dir("aggregate");
  const auto out = dir.path() / "agg.json";
  const auto r = runCommand(
      std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(fixtureRuns()) + " --out " + quoted(out),
      dir.path());
  INFO(r.output);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.output, Contains("6 run folders") && Contains("AE-GSBFN") && Contains("A-GSBFN"));
  const JsonValue j = JsonValue::parse(readFile(out), out.string());
  const auto& m = j.find("methods")->array();
  REQUIRE(m.size() == 2);
  CHECK(m[0].find("method")->string() == "ae");
  CHECK(m[0].find("succeeded")->number() == 3);
  CHECK(m[0].find("first_success_trial")->find("median")->number() == 16);
  CHECK(m[1].find("succeeded")->number() == 2);
  CHECK(m[1].find("first_success_trial")->find("max")->number() == 28);
  CHECK(m[1].find("actor_units_last")->find("mean")->number() == Approx(23));
  CHECK(m[1].find("critic_units_last")->find("sd")->number() == Approx(2));
  CHECK(m[0].find("success_rate_last_100")->find("mean")->number() == Approx(0.5));
  const std::string table = readFile(dir.path() / "agg.txt");
  CHECK_THAT(table, Contains("16.0 / 11 / 21") && Contains("12.00 +- 2.00") &&
                        Contains("AE-GSBFN vs A-GSBFN, paired by seed (3 seeds)"));
  CHECK(j.find("paired")->array().size() == 1);
  CHECK_FALSE(m[0].find("units_at_trial"));

  const auto at = runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(fixtureRuns()) +
                                 " --units-at 30 --out " + quoted(out),
                             dir.path());
  REQUIRE(at.exitCode == 0);
  CHECK_THAT(at.output, Contains("at trial 30 (3 runs) actor units 12.00 +- 2.00"));
  const auto bad = runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(fixtureRuns()) +
                                  " --units-at 0 --out " + quoted(out),
                              dir.path());
  CHECK(bad.exitCode != 0);
  CHECK_THAT(bad.output, Contains("--units-at"));
}

TEST_CASE("aegsbfn-plot on the fixture writes valid SVG figures with the expected series",
          "[tools][programs]") {
  ScratchDir dir("plot");
  const auto figs = dir.path() / "figs";
  const auto traj = fixtureRuns() / "standup" / "ae" / "seed-000" / "trajectory-trial-00025.csv";
  const auto r =
      runCommand(std::string(AEGSBFN_PLOT_EXE) + " " + quoted(fixtureRuns()) + " --out " +
                     quoted(figs) + " --trajectory " + quoted(traj) + " --snapshots 0,0.5,1,1.5,2",
                 dir.path());
  INFO(r.output);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.output, Contains("7 figure(s) written"));
  for (const char* name : {"actor-units.svg", "critic-units.svg", "success-rate.svg", "return.svg",
                           "length.svg", "chest-height.svg"}) {
    INFO(name);
    const std::string text = readFile(figs / name);
    REQUIRE_NOTHROW(XmlChecker::parse(text));
    CHECK(polylinesOf(text, "AE-GSBFN") == 1);
    CHECK(polylinesOf(text, "A-GSBFN") == 1);
    CHECK_THAT(text, Contains("viewBox=") && Contains("<title>"));
  }
  const std::string stick = readFile(figs / "stick-trajectory-trial-00025.svg");
  for (const char* label : {"t = 0.00 s", "t = 0.50 s", "t = 1.00 s", "t = 1.50 s", "t = 2.00 s"})
    CHECK(polylinesOf(stick, label) == 1);
}

TEST_CASE("aegsbfn-plot skips figures without data and fails on malformed input",
          "[tools][programs]") {
  ScratchDir dir("plot-bad");
  const auto runs = dir.path() / "runs";
  const auto monitor = runs / "ae" / "seed-000" / "monitor.csv";
  writeFile(monitor,
            "#{\"t_start\": 0, \"env_id\": \"standup\"}\n"
            "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n"
            "1,2,3,1,0,1,1,0,0\n");
  auto r = runCommand(
      std::string(AEGSBFN_PLOT_EXE) + " " + quoted(runs) + " --out " + quoted(dir.path() / "figs"),
      dir.path());
  INFO(r.output);
  CHECK(r.exitCode == 0);
  CHECK_THAT(r.output, Contains("skipped chest-height.svg: no trajectory CSV"));
  CHECK(std::filesystem::exists(dir.path() / "figs" / "actor-units.svg"));

  writeFile(monitor, readFile(monitor) + "1,2,3,2,0,1,oops,0,0\n");
  r = runCommand(
      std::string(AEGSBFN_PLOT_EXE) + " " + quoted(runs) + " --out " + quoted(dir.path() / "figs"),
      dir.path());
  CHECK(r.exitCode != 0);
  CHECK_THAT(r.output, Contains(monitor.string() + ":4: column 'critic_units'"));
  r = runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(runs), dir.path());
  CHECK(r.exitCode != 0);
  CHECK_THAT(r.output, Contains(monitor.string() + ":4:"));

  r = runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(dir.path() / "figs"),
                 dir.path());
  CHECK(r.exitCode != 0);
  CHECK_THAT(r.output, Contains("no run folder"));

  const auto badTraj = dir.path() / "t.csv";
  writeFile(badTraj, "time,hip_pitch,knee\n0,0,0\n");
  r = runCommand(std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(dir.path() / "figs") +
                     " --trajectory " + quoted(badTraj),
                 dir.path());
  CHECK(r.exitCode != 0);
  CHECK_THAT(r.output, Contains(badTraj.string()) && Contains("'ankle_pitch'"));
}

TEST_CASE("aegsbfn-aggregate and aegsbfn-plot read their numbers with the config's parser",
          "[tools][programs]") {
  ScratchDir dir("numbers");
  for (const auto& [command, message] :
       {std::pair<std::string, std::string>{
            std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(fixtureRuns()) + " --last 0",
            "--last: expected a whole number from 1 to 18446744073709551615, got '0'"},
        {std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(fixtureRuns()) + " --last -1",
         "--last: expected a whole number from 1 to 18446744073709551615, got '-1'"},
        {std::string(AEGSBFN_PLOT_EXE) + " " + quoted(fixtureRuns()) + " --out " +
             quoted(dir.path() / "figs") + " --l-stand nan",
         "--l-stand: expected a finite number"}}) {
    const auto r = runCommand(command, dir.path());
    INFO(command << "\n" << r.output);
    CHECK(r.exitCode == 2);
    CHECK_THAT(r.output, Contains(message));
  }
  CHECK_FALSE(std::filesystem::exists(dir.path() / "figs"));
}

TEST_CASE(
    "aegsbfn-aggregate counts runs stopped by run.stop_when_kept at --units-at and reports "
    "their stop trials",
    "[tools][programs]") {
  // AE: seed 0 stopped at 3 with 4 actor units, seed 1 learned 6 trials (6
  // actor units at trial 5), seed 2 has 4 trials so far (left out at 5).
  using aegsbfn::test::writeStopRuleRun;
  ScratchDir dir("aggregate-stopped");
  const auto runs = dir.path() / "runs";
  writeStopRuleRun(runs / "ae" / "seed-000", "ae", 0, {2, 3, 4}, {5, 6, 7}, "3");
  writeStopRuleRun(runs / "ae" / "seed-001", "ae", 1, {1, 2, 3, 4, 6, 8}, {1, 2, 3, 4, 5, 6},
                   "null");
  writeStopRuleRun(runs / "ae" / "seed-002", "ae", 2, {9, 9, 9, 9}, {9, 9, 9, 9}, "");
  const auto out = dir.path() / "agg.json";
  const auto r = runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(runs) +
                                " --units-at 5 --out " + quoted(out),
                            dir.path());
  INFO(r.output);
  REQUIRE(r.exitCode == 0);
  CHECK_THAT(r.output,
             Contains("1 runs stopped by run.stop_when_kept, at trial median / min / max 3.0 / 3 "
                      "/ 3") &&
                 Contains("at trial 5 (2 runs, 1 of them stopped earlier, with their last units) "
                          "actor units 5.00 +- 1.41, critic units 6.00 +- 1.41"));
  const JsonValue j = JsonValue::parse(readFile(out), out.string());
  const JsonValue& m = j.find("methods")->array().at(0);
  CHECK(m.find("runs_stopped_when_kept")->number() == 1);
  CHECK(m.find("stopped_at_trial")->find("median")->number() == 3);
  CHECK(m.find("units_at_trial")->find("actor")->find("mean")->number() == Approx(5));
  CHECK(m.find("units_at_trial")->find("actor")->find("n")->number() == 2);
  CHECK(m.find("units_at_trial")->find("runs_stopped_before")->number() == 1);

  // A stopped_at_trial that is not the monitor's last trial stops the program.
  writeStopRuleRun(runs / "ae" / "seed-000", "ae", 0, {2, 3, 4}, {5, 6, 7}, "2");
  const auto bad =
      runCommand(std::string(AEGSBFN_AGGREGATE_EXE) + " " + quoted(runs) + " --out " + quoted(out),
                 dir.path());
  CHECK(bad.exitCode == 1);
  CHECK_THAT(bad.output, Contains((runs / "ae" / "seed-000" / "summary.json").string() +
                                  ": key 'stopped_at_trial'"));
}
