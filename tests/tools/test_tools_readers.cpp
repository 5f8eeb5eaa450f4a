// Readers and aggregation of the tools: the strict JSON and CSV readers, run
// folders read from the fixture (tests/data/runs, see make_fixture.sh for
// its design) and the aggregate numbers against values derived by hand from
// that design.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "json_value.hpp"
#include "method_summary.hpp"
#include "run_folder.hpp"
#include "seed_band.hpp"
#include "tools_test_support.hpp"

using namespace aegsbfn::tools;
using aegsbfn::test::fixtureRuns;
using aegsbfn::test::ScratchDir;
using aegsbfn::test::writeFile;
using Catch::Matchers::Contains;

TEST_CASE("JsonValue reads strict JSON", "[tools][json]") {
  const JsonValue v = JsonValue::parse(
      R"({"a": 1.5e2, "b": [true, false, null], "s": "x\"\u00e9\n", "o": {"k": -0}})", "doc");
  REQUIRE(v.isObject());
  CHECK(v.find("a")->number() == 150.0);
  CHECK(v.find("b")->array().size() == 3);
  CHECK(v.find("b")->array()[0].boolean());
  CHECK(v.find("b")->array()[2].isNull());
  CHECK(v.find("s")->string() == "x\"\xc3\xa9\n");
  CHECK(v.find("o")->find("k")->number() == 0.0);
  CHECK(v.find("missing") == nullptr);
  CHECK(JsonValue::parse(JsonValue::quote("a\"b\\c\n\x01"), "q").string() == "a\"b\\c\n\x01");
}

TEST_CASE("JsonValue rejects malformed JSON with source, line and column", "[tools][json]") {
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": 1,}", "f.json"),
                    Contains("f.json:1:9: ") && Contains("expected string literal"));
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": 1}\n x", "f.json"),
                    Contains("f.json:2:2: ") && Contains("expected end of input"));
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": NaN}", "f.json"), Contains("f.json:1:7: "));
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": 01}", "f.json"), Contains("f.json:1:8: "));
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": 1, \"a\": 2}", "f.json"),
                    Contains("f.json: expected unique keys") && Contains("a second 'a'"));
  // The same key in different objects is fine.
  CHECK(JsonValue::parse("{\"o\": {\"a\": 1}, \"p\": {\"a\": 1, \"b\": {\"b\": 2}}}", "f.json")
            .find("p")
            ->find("b")
            ->find("b")
            ->number() == 2.0);
  CHECK_THROWS_WITH(JsonValue::parse("[1, 2", "f.json"),
                    Contains("f.json:1:6: ") && Contains("unexpected end of input; expected ']'"));
  CHECK_THROWS_WITH(JsonValue::parse("\"abc", "f.json"), Contains("missing closing quote"));
  CHECK_THROWS_WITH(JsonValue::parse("", "f.json"),
                    Contains("f.json:1:1: ") && Contains("unexpected end of input"));
  CHECK_THROWS_WITH(JsonValue::parse("// c\n{}", "f.json"), Contains("f.json:1:1: "));
  // A JSON line embedded in another file counts from where it starts there.
  CHECK_THROWS_WITH(JsonValue::parse("{\"a\": x}", "m.csv", 1, 2), Contains("m.csv:1:8: "));
  // Nesting: 64 levels read, 65 refused (and far deeper input does not recurse).
  const auto nested = [](int n) { return std::string(n, '[') + std::string(n, ']'); };
  CHECK(JsonValue::parse(nested(64), "f.json").array().size() == 1);
  CHECK_THROWS_WITH(JsonValue::parse(nested(65), "f.json"), Contains("deeper than 64"));
  CHECK_THROWS_WITH(JsonValue::parse(nested(100000), "f.json"), Contains("deeper than 64"));
}

TEST_CASE("CsvTable reads a header, quoted fields and comments, names file and line",
          "[tools][csv]") {
  const CsvTable t =
      CsvTable::parse("#{\"x\": 1}\r\na,b,c\r\n1,\"q, \"\"r\"\"\",3\r\n\r\n4,,6\n", "t.csv");
  REQUIRE(t.comments().size() == 1);
  CHECK(t.comments()[0].first == "{\"x\": 1}");
  CHECK(t.rows() == 2);
  CHECK(t.lineOf(1) == 5);
  CHECK(t.numbers("a") == std::vector<double>{1, 4});
  CHECK(t.numbers("c") == std::vector<double>{3, 6});
  CHECK_THROWS_WITH(t.numbers("b"), Contains("t.csv:3: column 'b'") && Contains("'q, \"r\"'"));
  CHECK_THROWS_WITH(t.numbers("d"), Contains("t.csv:2") && Contains("'d'"));
  CHECK_THROWS_WITH(CsvTable::parse("a,b\n1,2\n3\n", "u.csv"),
                    Contains("u.csv:3: expected 2 fields") && Contains("got 1"));
  CHECK_THROWS_WITH(CsvTable::parse("a,a\n", "u.csv"), Contains("u.csv:1") && Contains("twice"));
  CHECK_THROWS_WITH(CsvTable::parse("# only a comment\n", "u.csv"), Contains("no header"));
  CHECK_THROWS_WITH(CsvTable::parse("a\n\"x\n", "u.csv"), Contains("u.csv:2: unterminated"));
  CHECK_THROWS_WITH(CsvTable::parse("a\n1e999\n", "u.csv").numbers("a"), Contains("u.csv:2"));
  CHECK_THROWS_WITH(CsvTable::parse("a\n 1\n", "u.csv").numbers("a"), Contains("u.csv:2"));
}

TEST_CASE("Statistics helpers: sample sd, median, moving mean, seed bands", "[tools][stats]") {
  const MeanSd m = meanSd({10, 12, 14});
  CHECK(m.mean == Approx(12));
  CHECK(m.sd == Approx(2));
  CHECK(meanSd({5}).sd == 0.0);
  CHECK(std::isnan(meanSd({}).mean));
  CHECK(median({3, 1, 2}) == 2);
  CHECK(median({4, 1, 3, 2}) == 2.5);
  CHECK(movingMean({1, 2, 3, 4}, 2) == std::vector<double>{1, 1.5, 2.5, 3.5});
  CHECK(movingMean({1, 2, 3}, 10) == std::vector<double>{1, 1.5, 2});
  CHECK_THROWS_AS(movingMean({1}, 0), std::invalid_argument);
  const SeedBand b = SeedBand::over({1, 2, 3}, {{1, 2, 3}, {3, 4}});
  CHECK(b.x == std::vector<double>{1, 2});
  CHECK(b.mean == std::vector<double>{2, 3});
  CHECK(b.sd[0] == Approx(std::sqrt(2.0)));
  CHECK(b.truncatedFrom == 3);
}

TEST_CASE("Run folders of the fixture are found, grouped and read", "[tools][runs]") {
  const auto runs = findRunFolders(fixtureRuns());
  REQUIRE(runs.size() == 6);
  // Sorted AE first, then A, by seed.
  const char* methods[] = {"ae", "ae", "ae", "a", "a", "a"};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(runs[i].method == methods[i]);
    CHECK(runs[i].seed == static_cast<long>(i % 3));
    CHECK(runs[i].task == "standup");
    CHECK(runs[i].trial.size() == 30);
  }
  // a/seed-001 has no summary.json: method, seed from the folder names,
  // task from the monitor header; the extra "note" column is ignored.
  CHECK_FALSE(runs[4].hasSummary);
  CHECK_FALSE(runs[4].firstSuccessTrial());
  CHECK(runs[0].firstSuccessTrial() == 11);
  CHECK(runs[0].summaryFirstSuccess == 11);
  CHECK(runs[0].evalMeanReturn == Approx(-0.5));
  CHECK(runs[5].firstSuccessTrial() == 28);
  CHECK_FALSE(runs[5].trialSucceeded(29));
  CHECK(runs[5].trialSucceeded(30));
  CHECK(runs[0].actorUnits.back() == 10);
  CHECK(runs[0].actorUnits.front() == 1);
  REQUIRE(runs[0].trajectories.size() == 1);
  CHECK(runs[0].trajectories[0].filename() == "trajectory-trial-00025.csv");
  CHECK(runs[3].trajectories.size() == 1);
  CHECK(runs[4].trajectories.size() == 1);
}

TEST_CASE("Aggregate numbers equal the values derived by hand from the fixture",
          "[tools][aggregate]") {
  const auto summary = summarizeMethods(findRunFolders(fixtureRuns()));
  REQUIRE(summary.size() == 2);
  const MethodSummary& ae = summary[0];
  const MethodSummary& a = summary[1];
  CHECK(ae.label == "AE-GSBFN");
  CHECK(a.label == "A-GSBFN");

  // AE: first successes 11, 16, 21; all later trials succeed.
  CHECK(ae.runs == 3);
  CHECK(ae.succeeded == 3);
  CHECK(ae.firstSuccessMedian == 16);
  CHECK(ae.firstSuccessMin == 11);
  CHECK(ae.firstSuccessMax == 21);
  CHECK(ae.actorUnits.mean == Approx(12));  // 10, 12, 14
  CHECK(ae.actorUnits.sd == Approx(2));
  CHECK(ae.criticUnits.mean == Approx(12));  // 9, 12, 15
  CHECK(ae.criticUnits.sd == Approx(3));
  // Success over the last min(100, 30) trials: 20/30, 15/30, 10/30.
  CHECK(ae.successRateLast100.mean == Approx(0.5));
  CHECK(ae.successRateLast100.sd == Approx(1.0 / 6.0));
  CHECK(ae.evalMeanReturn.mean == Approx(-1.5));  // -0.5, -1.5, -2.5

  // A: seed 0 from 25 on (6 successes), seed 1 never, seed 2 at 28 and 30.
  CHECK(a.runs == 3);
  CHECK(a.succeeded == 2);
  CHECK(a.firstSuccessMedian == 26.5);
  CHECK(a.firstSuccessMin == 25);
  CHECK(a.firstSuccessMax == 28);
  CHECK(a.actorUnits.mean == Approx(23));  // 20, 22, 27
  CHECK(a.actorUnits.sd == Approx(std::sqrt(13.0)));
  CHECK(a.criticUnits.mean == Approx(20));  // 18, 20, 22
  CHECK(a.criticUnits.sd == Approx(2));
  CHECK(a.successRateLast100.mean == Approx(8.0 / 90.0));
  CHECK(a.successRateLast100.sd == Approx(std::sqrt(84.0 / 9.0) / 30.0));
  CHECK(a.evalMeanReturn.n == 2);  // seed 1 has no summary.json

  // A shorter window: AE's last 10 trials all succeed.
  const auto last10 = summarizeMethods(findRunFolders(fixtureRuns()), 10);
  CHECK(last10[0].successRateLast100.mean == 1.0);
  CHECK(last10[1].successRateLast100.mean == Approx((6.0 + 0.0 + 2.0) / 30.0));

  // The JSON rendering parses back to the same numbers.
  const JsonValue j = JsonValue::parse(summaryJson(summary), "aggregate.json");
  const auto& methods = j.find("methods")->array();
  REQUIRE(methods.size() == 2);
  CHECK(methods[1].find("label")->string() == "A-GSBFN");
  CHECK(methods[1].find("first_success_trial")->find("median")->number() == 26.5);
  CHECK(methods[0].find("actor_units_last")->find("sd")->number() == Approx(2));
  CHECK(methods[0].find("seeds")->array().size() == 3);
  const std::string table = summaryTable(summary);
  CHECK_THAT(table, Contains("AE-GSBFN") && Contains("3/3") && Contains("2/3") &&
                        Contains("26.5 / 25 / 28") && Contains("23.00 +- 3.61"));
}

TEST_CASE("Aggregate: successes, median over all seeds, units at a trial, paired comparison",
          "[tools][aggregate]") {
  const auto runs = findRunFolders(fixtureRuns());
  const auto summary = summarizeMethods(runs, 100, 30);
  REQUIRE(summary.size() == 2);
  // AE: first successes 11, 16, 21, then every trial: 20, 15, 10 successes.
  CHECK(summary[0].firstSuccessMedianAll == 16);
  CHECK(summary[0].successes.mean == Approx(15));
  CHECK(summary[0].successes.sd == Approx(5));
  // A: 25, never, 28 (successes 6, 0, 2): the seed without one counts as
  // later than any trial, so the median over all three is 28.
  CHECK(summary[1].firstSuccessMedianAll == 28);
  CHECK(summary[1].successes.mean == Approx(8.0 / 3.0));
  // Trial 30 is every run's last: the same numbers as the last row.
  CHECK(summary[0].unitsAtTrial == 30);
  CHECK(summary[0].actorUnitsAt.mean == summary[0].actorUnits.mean);
  CHECK(summary[1].criticUnitsAt.sd == summary[1].criticUnits.sd);
  CHECK(summary[1].actorUnitsAt.n == 3);
  // A trial no run reached: no runs, no numbers.
  const auto beyond = summarizeMethods(runs, 100, 31);
  CHECK(beyond[0].actorUnitsAt.n == 0);
  CHECK(std::isnan(beyond[0].actorUnitsAt.mean));
  CHECK_FALSE(summarizeMethods(runs)[0].unitsAtTrial);

  // Seed by seed: actor AE 10, 12, 14 vs A 20, 22, 27 (differences -10,
  // -10, -13: mean -11, sd sqrt(3), t -11); critic 9, 12, 15 vs 18, 20, 22
  // (-9, -8, -7: mean -8, sd 1, t -8 sqrt(3)).
  const auto pairs = comparePairs(runs);
  REQUIRE(pairs.size() == 1);
  const PairedComparison& c = pairs[0];
  CHECK(c.first == "AE-GSBFN");
  CHECK(c.second == "A-GSBFN");
  CHECK(c.seeds == 3);
  CHECK(c.actorFewer == 3);
  CHECK(c.actorTies == 0);
  CHECK(c.actorDifference.mean == Approx(-11));
  CHECK(c.actorDifference.sd == Approx(std::sqrt(3.0)));
  CHECK(c.actorT == Approx(-11));
  CHECK(c.criticFewer == 3);
  CHECK(c.criticDifference.mean == Approx(-8));
  CHECK(c.criticT == Approx(-8 * std::sqrt(3.0)));

  // A method alone is compared with nothing; a seed only one method has is
  // left out.
  std::vector<RunFolder> aeAndOneA(runs.begin(), runs.begin() + 4);  // AE 0-2, A seed 0
  CHECK(comparePairs(std::vector<RunFolder>(runs.begin(), runs.begin() + 3)).empty());
  const auto one = comparePairs(aeAndOneA);
  REQUIRE(one.size() == 1);
  CHECK(one[0].seeds == 1);
  CHECK(one[0].actorDifference.mean == Approx(-10));
  CHECK(std::isnan(one[0].actorT));  // one seed: no spread, no t

  const JsonValue j = JsonValue::parse(summaryJson(summary, pairs), "aggregate.json");
  const auto& methods = j.find("methods")->array();
  CHECK(methods[1].find("first_success_trial")->find("median_all")->number() == 28);
  CHECK(methods[0].find("successes")->find("mean")->number() == Approx(15));
  CHECK(methods[0].find("units_at_trial")->find("trial")->number() == 30);
  const auto& paired = j.find("paired")->array();
  REQUIRE(paired.size() == 1);
  CHECK(paired[0].find("actor")->find("fewer")->number() == 3);
  CHECK(paired[0].find("critic")->find("t")->number() == Approx(-8 * std::sqrt(3.0)));
  CHECK(JsonValue::parse(summaryJson(summary), "no-pairs.json").find("paired")->array().empty());
  CHECK_THAT(summaryTable(summary, pairs),
             Contains("AE-GSBFN vs A-GSBFN, paired by seed (3 seeds): actor units fewer on 3") &&
                 Contains("difference -11.00 +- 1.73 (t -11.00)") &&
                 Contains("median over all seeds (none = later than every trial) 28.0") &&
                 Contains("at trial 30 (3 runs) actor units 23.00 +- 3.61"));
}

TEST_CASE("Malformed run files fail naming the file and line", "[tools][runs]") {
  ScratchDir dir("malformed");
  const std::string head =
      "#{\"t_start\": 0, \"env_id\": \"standup\"}\n"
      "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n"
      "1,2,3,1,0,1,1,0,0\n";
  const auto run = dir.path() / "ae" / "seed-000";
  const std::string monitor = (run / "monitor.csv").string();

  writeFile(run / "monitor.csv", head + "1,2,3,2,0,1\n");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(monitor + ":4: expected 9 fields"));
  writeFile(run / "monitor.csv", head + "1,2,3,2,x,1,1,0,0\n");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(monitor + ":4: column 'success'"));
  writeFile(run / "monitor.csv", head + "1,2,3,2,2,1,1,0,0\n");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(monitor + ":4") && Contains("0 or 1"));
  writeFile(run / "monitor.csv", head + "1,2,3,1,0,1,1,0,0\n");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(monitor + ":4: column 'trial'"));
  writeFile(run / "monitor.csv", "#{\"t_start\": 0,\n" + head.substr(head.find('\n') + 1));
  CHECK_THROWS_WITH(readRunFolder(run),
                    Contains(monitor + ":1:16: ") && Contains("expected string literal"));
  writeFile(run / "monitor.csv", "r,l,success\n1,2,0\n");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(monitor + ":1") && Contains("'actor_units'"));

  writeFile(run / "monitor.csv", head);
  writeFile(run / "summary.json", "{\"growth\": \"ae\",\n \"seed\": 1,\n}\n");
  const std::string summary = (run / "summary.json").string();
  CHECK_THROWS_WITH(readRunFolder(run), Contains(summary + ":3:1"));
  writeFile(run / "summary.json", "{\"growth\": 3}");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(summary) && Contains("'growth'"));
  writeFile(run / "summary.json", "{\"first_success_trial\": \"12\"}");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(summary) && Contains("first_success_trial"));
  writeFile(run / "summary.json",
            "{\"growth\": \"ae\", \"seed\": 0, \"first_success_trial\": null}");
  CHECK(readRunFolder(run).method == "ae");

  ScratchDir empty("empty");
  CHECK_THROWS_WITH(findRunFolders(empty.path()),
                    Contains(empty.path().string()) && Contains("no run folder"));
  CHECK_THROWS_WITH(findRunFolders(empty.path() / "missing"), Contains("not a folder"));
}

TEST_CASE("Aggregate: final greedy controllers that stand and the perturbed-start success rate",
          "[tools][aggregate]") {
  // Four AE runs of 3 trials; summary.json gives the final greedy evaluation
  // (eval_successes of eval_episodes) and the perturbed starts:
  //   seed 0: 1 of 1 stands, perturbed 19 of 20 (0.95)
  //   seed 1: 0 of 1,        perturbed 4 of 20 (0.20)
  //   seed 2: 2 of 2,        perturbed 18 of 20 (0.90)
  //   seed 3: no evaluation (eval_episodes 0), no perturbed keys
  // so 2 of the 3 evaluated runs stand, the perturbed rate is
  // 0.95, 0.20, 0.90: mean 0.6833, sd 0.4193 (n - 1), and 2 runs reach 0.9.
  // best_eval_success_rate (--eval-every): seed 0 1, seed 1 0.5, seed 2
  // null (no evaluation during learning), seed 3 absent: 1 of 2 succeeds.
  ScratchDir dir("aggregate-greedy");
  const struct {
    int seed, episodes, successes, perturbedSuccesses;
  } runs[] = {{0, 1, 1, 19}, {1, 1, 0, 4}, {2, 2, 2, 18}, {3, 0, 0, -1}};
  for (const auto& r : runs) {
    const auto folder = dir.path() / "standup" / "ae" / ("seed-00" + std::to_string(r.seed));
    writeFile(folder / "monitor.csv",
              "#{\"t_start\": 1.0, \"env_id\": \"standup\"}\n"
              "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n"
              "-1,10,0.1,1,0,3,4,1,0\n-1,10,0.2,2,1,3,4,0,0\n-1,10,0.3,3,1,3,4,0,0\n");
    std::string summary =
        "{\"task\": \"standup\", \"growth\": \"ae\", \"seed\": " + std::to_string(r.seed) +
        ", \"eval_episodes\": " + std::to_string(r.episodes) +
        ", \"eval_successes\": " + std::to_string(r.successes);
    if (r.perturbedSuccesses >= 0)
      summary += ", \"perturbed_eval_episodes\": 20, \"perturbed_eval_successes\": " +
                 std::to_string(r.perturbedSuccesses);
    const char* best[] = {"1", "0.5", "null"};
    if (r.seed < 3) summary += std::string(", \"best_eval_success_rate\": ") + best[r.seed];
    writeFile(folder / "summary.json", summary + "}\n");
  }
  const auto summary = summarizeMethods(findRunFolders(dir.path()));
  REQUIRE(summary.size() == 1);
  const MethodSummary& s = summary[0];
  CHECK(s.runs == 4);
  CHECK(s.finalGreedyRuns == 3);
  CHECK(s.finalGreedyStands == 2);
  CHECK(s.bestGreedyRuns == 2);
  CHECK(s.bestGreedySucceeds == 1);
  CHECK(s.perturbedSuccessRate.n == 3);
  CHECK(s.perturbedSuccessRate.mean == Approx((0.95 + 0.20 + 0.90) / 3.0));
  CHECK(s.perturbedSuccessRate.sd == Approx(0.41932485418030));
  CHECK(s.perturbedAtLeast90 == 2);
  CHECK(s.successRateLast100.mean == Approx(2.0 / 3.0));  // the learning trials: 2 of 3
  CHECK(s.lastWindowAtLeastHalf == 4);                    // 2 of 3 in every run
  CHECK(s.lengthLast100.mean == Approx(10.0));

  const JsonValue j = JsonValue::parse(summaryJson(summary), "aggregate.json");
  const JsonValue& m = j.find("methods")->array()[0];
  CHECK(m.find("final_greedy")->find("stands")->number() == 2);
  CHECK(m.find("best_greedy")->find("succeeds")->number() == 1);
  CHECK(m.find("best_greedy")->find("runs")->number() == 2);
  CHECK(m.find("final_greedy")->find("runs")->number() == 3);
  CHECK(m.find("perturbed_success_rate")->find("mean")->number() == Approx(0.683333333));
  CHECK(m.find("perturbed_at_least_90")->number() == 2);
  CHECK(m.find("runs_success_rate_last_100_at_least_half")->number() == 4);
  CHECK(m.find("length_last_100")->find("mean")->number() == Approx(10.0));
  CHECK_THAT(summaryTable(summary),
             Contains("final greedy controller succeeds on 2 of 3 runs that evaluated it") &&
                 Contains("4 runs succeed in at least half of their last 100 trials") &&
                 Contains("trial length over the last 100 trials 10.0 +- 0.0 steps") &&
                 Contains("perturbed starts stood 0.683 +- 0.419 (3 runs, 2 at >= 0.9)") &&
                 Contains("best greedy controller during learning (checkpoint-best) succeeds "
                          "on 1 of 2 runs with --eval-every"));
}

TEST_CASE("Run folders read stopped_at_trial and reject a bad one naming the file",
          "[tools][runs]") {
  // A value, null, absent (an older folder); then bad ones.
  using aegsbfn::test::writeStopRuleRun;
  ScratchDir dir("stopped-at");
  const auto run = dir.path() / "ae" / "seed-000";
  const std::string summary = (run / "summary.json").string();
  const std::string monitor = (run / "monitor.csv").string();
  writeStopRuleRun(run, "ae", 0, {1, 2, 3}, {1, 2, 3}, "3");
  CHECK(readRunFolder(run).stoppedAtTrial == 3);
  writeStopRuleRun(run, "ae", 0, {1, 2, 3}, {1, 2, 3}, "null");
  CHECK_FALSE(readRunFolder(run).stoppedAtTrial);
  writeStopRuleRun(run, "ae", 0, {1, 2, 3}, {1, 2, 3}, "");  // an older folder
  CHECK_FALSE(readRunFolder(run).stoppedAtTrial);

  writeStopRuleRun(run, "ae", 0, {1, 2, 3}, {1, 2, 3}, "2");
  CHECK_THROWS_WITH(readRunFolder(run),
                    Contains(summary + ": key 'stopped_at_trial': expected the last trial of " +
                             monitor + " (3), got 2"));
  for (const char* bad : {"2.5", "\"3\"", "-3", "true"}) {
    INFO(bad);
    writeStopRuleRun(run, "ae", 0, {1, 2, 3}, {1, 2, 3}, bad);
    CHECK_THROWS_WITH(readRunFolder(run),
                      Contains(summary + ": key 'stopped_at_trial': expected a whole number or "
                                         "null"));
  }
  writeStopRuleRun(run, "ae", 0, {}, {}, "0");
  CHECK_THROWS_WITH(readRunFolder(run), Contains(summary + ": key 'stopped_at_trial'") &&
                                            Contains("(none, it has no trial), got 0"));
}

TEST_CASE(
    "Aggregate: stopped runs count at a later trial with their last units and report "
    "their stop trials",
    "[tools][aggregate]") {
  // AE, units at trial 5 (actor / critic):
  //   seed 0: stopped at 3, last row 4 / 7        -> counts with 4 / 7
  //   seed 1: 6 trials, no stop, trial 5: 6 / 5   -> 6 / 5
  //   seed 2: 4 trials, no stop (unfinished)      -> left out
  //   seed 3: stopped at 7, trial 5: 2 / 3        -> 2 / 3
  //   seed 4: stopped at 5, trial 5: 8 / 5        -> 8 / 5
  // so actor 4, 6, 2, 8 (mean 5, sd sqrt(20/3)), critic 7, 5, 3, 5 (mean 5,
  // sd sqrt(8/3)) over 4 runs, 1 of them stopped before trial 5; 3 runs
  // stopped, at 3, 7, 5 (median 5). A: two full runs, no stop.
  using aegsbfn::test::writeStopRuleRun;
  ScratchDir dir("aggregate-stopped");
  const auto ae = dir.path() / "standup" / "ae";
  writeStopRuleRun(ae / "seed-000", "ae", 0, {2, 3, 4}, {5, 6, 7}, "3");
  writeStopRuleRun(ae / "seed-001", "ae", 1, {1, 2, 3, 4, 6, 8}, {1, 2, 3, 4, 5, 6}, "null");
  writeStopRuleRun(ae / "seed-002", "ae", 2, {9, 9, 9, 9}, {9, 9, 9, 9}, "");
  writeStopRuleRun(ae / "seed-003", "ae", 3, {1, 1, 1, 1, 2, 2, 2}, {3, 3, 3, 3, 3, 3, 3}, "7");
  writeStopRuleRun(ae / "seed-004", "ae", 4, {1, 2, 3, 4, 8}, {1, 2, 3, 4, 5}, "5");
  const auto a = dir.path() / "standup" / "a";
  writeStopRuleRun(a / "seed-000", "a", 0, {1, 2, 3, 4, 5}, {1, 2, 3, 4, 5}, "null");
  writeStopRuleRun(a / "seed-001", "a", 1, {1, 2, 3, 4, 7}, {1, 2, 3, 4, 7}, "");
  const auto runs = findRunFolders(dir.path());
  const auto summary = summarizeMethods(runs, 100, 5);
  REQUIRE(summary.size() == 2);
  const MethodSummary& s = summary[0];
  CHECK(s.method == "ae");
  CHECK(s.actorUnitsAt.n == 4);
  CHECK(s.actorUnitsAt.mean == Approx(5));
  CHECK(s.actorUnitsAt.sd == Approx(std::sqrt(20.0 / 3.0)));
  CHECK(s.criticUnitsAt.mean == Approx(5));
  CHECK(s.criticUnitsAt.sd == Approx(std::sqrt(8.0 / 3.0)));
  CHECK(s.unitsAtStoppedBefore == 1);
  CHECK(s.stoppedWhenKept == 3);
  CHECK(s.stoppedAtMedian == 5);
  CHECK(s.stoppedAtMin == 3);
  CHECK(s.stoppedAtMax == 7);
  // The other numbers stay per run: the last rows, the trials learned.
  CHECK(s.actorUnits.mean == Approx((4 + 8 + 9 + 2 + 8) / 5.0));
  CHECK(s.trials.mean == Approx((3 + 6 + 4 + 7 + 5) / 5.0));
  const MethodSummary& none = summary[1];
  CHECK(none.stoppedWhenKept == 0);
  CHECK(std::isnan(none.stoppedAtMedian));
  CHECK(none.actorUnitsAt.n == 2);
  CHECK(none.unitsAtStoppedBefore == 0);

  // Beyond every run: only the three stopped ones count, with their last rows.
  const auto beyond = summarizeMethods(runs, 100, 8);
  CHECK(beyond[0].actorUnitsAt.n == 3);
  CHECK(beyond[0].actorUnitsAt.mean == Approx((4 + 2 + 8) / 3.0));
  CHECK(beyond[0].unitsAtStoppedBefore == 3);
  CHECK(beyond[1].actorUnitsAt.n == 0);

  const JsonValue j = JsonValue::parse(summaryJson(summary), "aggregate.json");
  const auto& methods = j.find("methods")->array();
  CHECK(methods[0].find("runs_stopped_when_kept")->number() == 3);
  const JsonValue* at = methods[0].find("stopped_at_trial");
  REQUIRE(at);
  CHECK(at->find("median")->number() == 5);
  CHECK(at->find("min")->number() == 3);
  CHECK(at->find("max")->number() == 7);
  CHECK(methods[0].find("units_at_trial")->find("runs_stopped_before")->number() == 1);
  CHECK(methods[0].find("units_at_trial")->find("actor")->find("n")->number() == 4);
  CHECK(methods[1].find("runs_stopped_when_kept")->number() == 0);
  REQUIRE(methods[1].find("stopped_at_trial"));
  CHECK(methods[1].find("stopped_at_trial")->isNull());
  const std::string table = summaryTable(summary);
  CHECK_THAT(table, Contains("AE-GSBFN: ") &&
                        Contains("; 3 runs stopped by run.stop_when_kept, at trial median / min / "
                                 "max 5.0 / 3 / 7") &&
                        Contains("at trial 5 (4 runs, 1 of them stopped earlier, with their last "
                                 "units) actor units 5.00 +- 2.58, critic units 5.00 +- 1.63"));
  // A method without a stopped run says nothing of the rule in the table.
  const std::string aLine = table.substr(table.find("standup A-GSBFN: "));
  CHECK_THAT(aLine.substr(0, aLine.find('\n')),
             !Contains("stop_when_kept") && Contains("at trial 5 (2 runs) actor units"));
}

TEST_CASE(
    "SeedBand carries stopped runs forward with their last value and cuts unstopped short "
    "ones",
    "[tools][stats]") {
  // Run 0 of 4 trials, run 1 stopped after 2 (carried: 5, 5 at trials 3-4).
  const SeedBand b = SeedBand::over({1, 2, 3, 4}, {{1, 2, 3, 7}, {3, 5}}, {false, true});
  CHECK(b.x == std::vector<double>{1, 2, 3, 4});
  CHECK(b.mean == std::vector<double>{2, 3.5, 4, 6});
  CHECK(b.sd[3] == Approx(std::sqrt(2.0)));
  CHECK(b.truncatedFrom == 0);
  CHECK(b.carried == 1);
  // An unstopped run of 3 trials still cuts the band there; the stopped run
  // is carried up to it.
  const SeedBand cut =
      SeedBand::over({1, 2, 3, 4}, {{1, 2, 3, 7}, {3, 5}, {2, 2, 2}}, {false, true, false});
  CHECK(cut.x == std::vector<double>{1, 2, 3});
  CHECK(cut.mean == std::vector<double>{2, 3, 10.0 / 3.0});
  CHECK(cut.truncatedFrom == 4);
  CHECK(cut.carried == 1);
  // The longest run stopped: nothing past it; every run stopped: none is cut.
  const SeedBand all = SeedBand::over({1, 2, 3}, {{1, 2, 3}, {4}}, {true, true});
  CHECK(all.mean == std::vector<double>{2.5, 3, 3.5});
  CHECK(all.truncatedFrom == 0);
  CHECK(all.carried == 1);
  // A stopped run that reaches the end is not counted as carried.
  CHECK(SeedBand::over({1, 2}, {{1, 2}, {3, 4}}, {true, false}).carried == 0);
  CHECK_THROWS_AS(SeedBand::over({1}, {{1}}, {true, false}), std::invalid_argument);
}
