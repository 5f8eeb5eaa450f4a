// Tests of the learning programs and their shared front end: short seeded
// learning runs with a real outcome, determinism, the command line's error
// handling (non-zero exit, no --out folder) and the run outputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/train.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "classic/maze_setup.hpp"
#include "classic/mountaincar_setup.hpp"
#include "classic/pendulum_setup.hpp"
#include "classic/swingup_setup.hpp"
#include "common/learning_program.hpp"
#include "common/number_parse.hpp"
#include "common/parameter_table.hpp"
#include "common/settling_run.hpp"
#include "succeeding_task.hpp"
#include "test_types.hpp"

namespace fs = std::filesystem;
using namespace aegsbfn;
using namespace aegsbfn::examples;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("aegsbfn-test-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

[[maybe_unused]] int run(const std::string& exe, const std::string& args) {
  const std::string cmd = exe + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

[[maybe_unused]] std::string runOutput(const std::string& exe, const std::string& args) {
  const fs::path f = freshDir("stderr");
  std::system((exe + " " + args + " >/dev/null 2>" + f.string()).c_str());
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  fs::remove(f);
  return s.str();
}

[[maybe_unused]] std::vector<std::string> monitorRowsWithoutTime(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (n++ < 2) continue;  // the '#' JSON line (t_start) and the header
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    REQUIRE(cells.size() == 9);
    cells[2].clear();  // t, the wall clock
    std::string joined;
    for (const auto& c : cells) joined += c + ",";
    rows.push_back(joined);
  }
  return rows;
}

// What one run of a program's defaults gives: the run of runLearningProgram
// (same task, agent, seeds and hook), without the outputs.
struct Outcome {
  EvalResult eval;
  std::int64_t successes = 0;
  std::optional<std::uint64_t> firstSuccess;  // 1-based
};

template <class Setup, class Growth = AeGsbfnGrowth>
Outcome learnWithDefaults(std::uint64_t seed) {
  Setup setup;
  auto task = setup.makeTask();
  auto agent = makeAgent<Setup, Growth, Growth>(setup, setup.agent, seed);
  if constexpr (requires { setup.beforeTraining(agent, task, std::nullopt); })  // as the front end
    REQUIRE_FALSE(setup.beforeTraining(agent, task, std::nullopt).has_value());
  TrainOptions options;
  options.trials = setup.run.trials;
  options.seed = seed;
  Outcome out;
  train(agent, task, options, [&](const TrialStats& s) {
    if (!s.success.value_or(false)) return;
    ++out.successes;
    if (!out.firstSuccess) out.firstSuccess = s.trial + 1;
  });
  out.eval = evaluateGreedy(agent, task, setup.run.evalEpisodes, seed);
  return out;
}

}  // namespace

// The learning tests run each program's built-in defaults on five or ten
// consecutive seeds and ask for the target on most of them, not on one: a
// single run is chaotic (one rounding difference in the library changes a
// seed's outcome), a rate over seeds is what the defaults were tuned for.
// docs/classic.md gives the rates measured on other seeds.

TEST_CASE("Pendulum (defaults): the -200 target on most seeds, far above an untrained agent",
          "[programs][learning]") {
  const std::uint64_t first = test::testSeed(1);
  {
    PendulumSetup setup;
    Pendulum task;
    auto untrained =
        makeAgent<PendulumSetup, AeGsbfnGrowth, AeGsbfnGrowth>(setup, setup.agent, first);
    CHECK(evaluateGreedy(untrained, task, 20, first).meanReturn < -900.0);
  }
  int met = 0;
  double sum = 0.0;
  for (std::uint64_t seed = first; seed < first + 5; ++seed) {
    const Outcome o = learnWithDefaults<PendulumSetup>(seed);
    INFO("seed " << seed << ": greedy mean return " << o.eval.meanReturn);
    CHECK(o.eval.episodes == 100);
    CHECK(o.firstSuccess.has_value());
    met += o.eval.meanReturn >= -200.0 ? 1 : 0;
    sum += o.eval.meanReturn;
  }
  INFO(met << " of 5 seeds at >= -200, mean " << sum / 5.0);
  CHECK(met >= 3);
  CHECK(sum / 5.0 > -300.0);
}

TEST_CASE("MountainCar (defaults): >= 90 on most seeds, AE-GSBFN on more than A-GSBFN",
          "[programs][learning]") {
  const std::uint64_t first = test::testSeed(1);
  int ae = 0, a = 0;
  for (std::uint64_t seed = first; seed < first + 10; ++seed) {
    const Outcome withElimination = learnWithDefaults<MountainCarSetup, AeGsbfnGrowth>(seed);
    const Outcome allocationOnly = learnWithDefaults<MountainCarSetup, AGsbfnGrowth>(seed);
    INFO("seed " << seed << ": AE " << withElimination.eval.meanReturn << ", A "
                 << allocationOnly.eval.meanReturn);
    CHECK(withElimination.firstSuccess.has_value());  // the low-pass noise finds the goal
    ae += withElimination.eval.meanReturn >= 90.0 ? 1 : 0;
    a += allocationOnly.eval.meanReturn >= 90.0 ? 1 : 0;
  }
  INFO("seeds at >= 90 of 10: AE " << ae << ", A " << a);
  CHECK(ae >= 8);
  CHECK(ae > a);
}

TEST_CASE("SwingUp (defaults): greedy swing-ups on most seeds", "[programs][learning]") {
  const std::uint64_t first = test::testSeed(1);
  int met = 0;
  for (std::uint64_t seed = first; seed < first + 5; ++seed) {
    const Outcome o = learnWithDefaults<SwingUpSetup>(seed);
    INFO("seed " << seed << ": " << o.eval.successes << " of " << o.eval.episodes
                 << " greedy episodes upright > 10 s");
    CHECK(o.firstSuccess.has_value());
    met += 2 * o.eval.successes >= o.eval.episodes ? 1 : 0;
  }
  INFO(met << " of 5 seeds succeed in at least half their greedy episodes");
  CHECK(met >= 3);
}

TEST_CASE("Maze (defaults): the goal is found on most seeds (A-GSBFN) and on several (AE-GSBFN)",
          "[programs][learning]") {
  // docs/classic.md: with the paper's AE values AE-GSBFN reaches the goal on
  // fewer seeds than A-GSBFN (41 against 50 of seeds 1-60).
  const std::uint64_t first = test::testSeed(1);
  int ae = 0, a = 0;
  for (std::uint64_t seed = first; seed < first + 10; ++seed) {
    ae += learnWithDefaults<MazeSetup, AeGsbfnGrowth>(seed).firstSuccess ? 1 : 0;
    a += learnWithDefaults<MazeSetup, AGsbfnGrowth>(seed).firstSuccess ? 1 : 0;
  }
  INFO("seeds that reached the goal in training, of 10: AE " << ae << ", A " << a);
  CHECK(a >= 6);
  CHECK(ae >= 4);
}

TEST_CASE(
    "betterEvaluation: the success rate first, then the mean return, or the mean length first "
    "with EvalRanking::Length",
    "[programs]") {
  const EvalScore none;  // no evaluation yet: any evaluation is better
  const EvalScore shortFall{0.0, -50.0, 250.0}, longFall{0.0, -300.0, 900.0},
      stamped{1.0, -400.0, 1790.0};
  for (const EvalRanking r : {EvalRanking::Return, EvalRanking::Length}) {
    CHECK(betterEvaluation(shortFall, none, r));
    CHECK(betterEvaluation(EvalScore{std::nan(""), -1e9, 1.0}, none, r));  // NaN rate counts as 0
    CHECK(betterEvaluation(stamped, longFall, r));  // the success rate comes first
    CHECK_FALSE(betterEvaluation(longFall, stamped, r));
    CHECK_FALSE(betterEvaluation(shortFall, shortFall, r));  // a tie keeps the earlier one
  }
  // Same rate: the default keeps the higher return (the earlier fall), the
  // length ranking the longer episode; equal lengths fall back to the return.
  CHECK(betterEvaluation(shortFall, longFall, EvalRanking::Return));
  CHECK_FALSE(betterEvaluation(longFall, shortFall, EvalRanking::Return));
  CHECK(betterEvaluation(longFall, shortFall, EvalRanking::Length));
  CHECK_FALSE(betterEvaluation(shortFall, longFall, EvalRanking::Length));
  CHECK(betterEvaluation(EvalScore{0.0, -40.0, 250.0}, shortFall, EvalRanking::Length));
  CHECK_FALSE(betterEvaluation(EvalScore{0.0, -60.0, 250.0}, shortFall, EvalRanking::Length));
}

TEST_CASE("ParameterTable: unknown keys and bad values name the key, file and line",
          "[programs][config]") {
  double gamma = 0.9;
  std::string growth = "ae";
  std::vector<double> shape{1.0};
  ParameterTable t;
  t.add("agent.gamma", &gamma, "discount");
  t.add("run.growth", &growth, "growth", {"ae", "a", "none"});
  t.add("agent.shape", &shape, "shape");
  const fs::path f = freshDir("cfg.yaml");
  { std::ofstream(f) << "agent:\n  gamma: 0.5\n  gama: 0.1\n  shape: [1, x]\nrun:\n  growth: b\n"; }
  try {
    t.load(f.string());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains(f.string() + ":3: agent.gama: unknown key"));
    CHECK_THAT(m, Catch::Contains(":4: agent.shape: entry 1: expected a finite number"));
    CHECK_THAT(m, Catch::Contains(":6: run.growth: expected one of ae, a, none, got 'b'"));
  }
  CHECK(gamma == 0.9);  // nothing assigned from an invalid file
  { std::ofstream(f) << "agent:\n  gamma: 0.5\n  shape: [2, 3.5]\n"; }
  t.load(f.string());
  CHECK(gamma == 0.5);
  CHECK(shape == std::vector<double>{2.0, 3.5});
  const YAML::Node back = YAML::Load(t.toYaml());
  CHECK(back["agent"]["gamma"].as<double>() == 0.5);
  CHECK(back["run"]["growth"].as<std::string>() == "ae");
  fs::remove(f);
}

TEST_CASE("ParameterTable: a key added to an earlier section is written into that section",
          "[programs][config]") {
  double a = 1.0, b = 2.0, c = 3.0;
  ParameterTable t;
  t.add("run.a", &a, "a");
  t.add("task.b", &b, "b");
  t.add("run.c", &c, "c");  // e.g. a program's own run.* key after the task's
  const std::string yaml = t.toYaml();
  CHECK(yaml == "run:\n  a: 1\n  c: 3\ntask:\n  b: 2\n");
  const fs::path f = freshDir("sections.yaml");
  { std::ofstream(f) << yaml; }
  a = b = c = 0.0;
  t.load(f.string());  // one run section: no "repeated section"
  CHECK((a == 1.0 && b == 2.0 && c == 3.0));
  fs::remove(f);
}

TEST_CASE("ParameterTable: only an optional list may be empty, and [] round-trips",
          "[programs][config]") {
  std::vector<double> shape{1.0}, range{0.5, 1.5};
  ParameterTable t;
  t.add("agent.shape", &shape, "shape");
  t.addOptionalList("task.range", &range, "range; empty: the model's");
  const fs::path f = freshDir("optional.yaml");
  { std::ofstream(f) << "agent:\n  shape: []\ntask:\n  range: []\n"; }
  try {
    t.load(f.string());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    CHECK_THAT(
        m, Catch::Contains(":2: agent.shape: expected a non-empty list of numbers, got a list"));
    CHECK_THAT(m, !Catch::Contains("task.range"));
  }
  CHECK(range.size() == 2);  // nothing assigned from an invalid file
  { std::ofstream(f) << "task:\n  range: []\n"; }
  t.load(f.string());
  CHECK(range.empty());
  { std::ofstream(f) << t.toYaml(); }  // the written config reads back the same
  range = {7.0};
  t.load(f.string());
  CHECK(range.empty());
  CHECK(shape == std::vector<double>{1.0});
  { std::ofstream(f) << "task:\n  range: 3\n"; }
  CHECK_THROWS_WITH(t.load(f.string()),
                    Catch::Contains("task.range: expected a list of numbers, got '3'"));
  fs::remove(f);
}

TEST_CASE(
    "number parser: whole numbers exact in their type's range, reals finite, no wrap or "
    "saturation",
    "[programs][config]") {
  std::string why;
  CHECK(parseWholeNumber<std::uint64_t>("18446744073709551615", 0, UINT64_MAX, why) == UINT64_MAX);
  CHECK_FALSE(parseWholeNumber<std::uint64_t>("18446744073709551616", 0, UINT64_MAX, why));
  CHECK(why ==
        "expected a whole number from 0 to 18446744073709551615, got '18446744073709551616'");
  CHECK_FALSE(parseWholeNumber<std::uint64_t>("-1", 0, UINT64_MAX, why));
  CHECK(why == "expected a whole number from 0 to 18446744073709551615, got '-1'");
  CHECK(parseWholeNumber<std::int64_t>("-9223372036854775808", INT64_MIN, INT64_MAX, why) ==
        INT64_MIN);
  CHECK_FALSE(parseWholeNumber<std::int64_t>("-9223372036854775809", INT64_MIN, INT64_MAX, why));
  CHECK_FALSE(parseWholeNumber<int>("2147483648", INT32_MIN, INT32_MAX, why));
  CHECK(why == "expected a whole number from -2147483648 to 2147483647, got '2147483648'");
  CHECK(parseWholeNumber<std::int64_t>("7", 0, 10, why) == 7);
  CHECK_FALSE(parseWholeNumber<std::int64_t>("11", 0, 10, why));
  for (const char* bad : {"", "-", "1e1", "1.0", "0x10", " 1", "1 ", "+1", "--1", "1,000"}) {
    INFO("'" << bad << "'");
    CHECK_FALSE(parseWholeNumber<std::int64_t>(bad, 0, 100, why));
    CHECK(why == "expected a whole number from 0 to 100, got '" + std::string(bad) + "'");
  }
  CHECK(parseRealNumber("0.25", why) == 0.25);
  CHECK(parseRealNumber("-1e-3", why) == -1e-3);
  CHECK(parseRealNumber("+2", why) == 2.0);
  for (const char* bad : {"", "nan", "inf", "-inf", ".inf", "1e999", "1.5x", "0x1p3", "--1"}) {
    INFO("'" << bad << "'");
    CHECK_FALSE(parseRealNumber(bad, why));
    CHECK_THAT(why, Catch::StartsWith("expected a finite number") &&
                        Catch::EndsWith("got '" + std::string(bad) + "'"));
  }
}

TEST_CASE(
    "ParameterTable: duplicate keys, repeated sections and a second document are errors "
    "naming FILE:LINE, and flags get the same number messages",
    "[programs][config]") {
  double gamma = 0.9, beta = 0.1;
  std::int64_t trials = 5;
  int steps = 200;
  std::uint64_t seed = 1;
  ParameterTable t;
  t.add("agent.gamma", &gamma, "g");
  t.add("agent.beta", &beta, "b");
  t.add("run.trials", &trials, "t");
  t.add("run.seed", &seed, "s");
  t.add("task.max_steps", &steps, "m");
  t.atLeast("run.trials", 0);
  const fs::path f = freshDir("dup.yaml");
  auto problem = [&](const std::string& text) {
    { std::ofstream(f) << text; }
    try {
      t.load(f.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(problem("agent:\n  gamma: 0.5\n  gamma: 0.6\n") ==
        f.string() + ":3: agent.gamma: duplicate key (first at line 2)");
  CHECK(problem("agent:\n  gamma: 0.5\nrun:\n  seed: 2\nagent:\n  beta: 0.2\n") ==
        f.string() + ":5: agent: repeated section (first at line 1)");
  CHECK(problem("agent:\n  gamma: 0.5\n---\nagent:\n  gamma: 0.6\n") ==
        f.string() + ":4: a second YAML document; a config file holds one");
  CHECK_THAT(problem("agent:\n  gamma: 0.5\n---\n"),
             Catch::StartsWith(f.string() + ":3: a second YAML document"));
  CHECK_THAT(problem("agent:\n  gamma: 0.5\n...\nagent:\n  gamma: 0.6\n"),
             Catch::StartsWith(f.string() + ":4: a second YAML document"));
  CHECK_THAT(problem("agent:\n  gamma: 0.5\n--- {agent: {gamma: 0.6}}\n"),
             Catch::StartsWith(f.string() + ":3: a second YAML document"));
  CHECK_THAT(problem("---\n---\n"), Catch::StartsWith(f.string() + ":2: a second YAML document"));
  CHECK(gamma == 0.9);  // nothing assigned from any of them
  CHECK(beta == 0.1);
  CHECK(problem("task:\n  max_steps: 4294967496\n") ==
        f.string() + ":2: task.max_steps: expected a whole number from -2147483648 to " +
            "2147483647, got '4294967496'");
  CHECK(problem("run:\n  trials: -1\n") ==
        f.string() + ":2: run.trials: expected a whole number from 0 to 9223372036854775807, " +
            "got '-1'");
  CHECK(problem("agent:\n  gamma: 1e999\n") ==
        f.string() + ":2: agent.gamma: expected a finite number within the range of a double " +
            "(magnitude 2.2e-308 to 1.8e308, or 0), got '1e999'");
  CHECK(steps == 200);
  // a retired key names the key that owns its value
  t.retire("task.dt", "the control period is agent.dt");
  CHECK(problem("task:\n  dt: 0.1\n") ==
        f.string() + ":2: task.dt: not a key: the control period is agent.dt");
  // one document with its optional markers, and markers only inside a value
  CHECK(problem("%YAML 1.2\n---\nagent:\n  gamma: 0.5\n...\n# end\n") == "no error");
  CHECK(gamma == 0.5);
  CHECK_THAT(problem("agent:\n  beta: 0.25 # --- not a marker\n  gamma: 0.6\n---- x\n"),
             !Catch::Contains("second YAML document"));
  CHECK(problem("agent:\n  gamma: \"a\n  --- b\"\n") ==
        f.string() + ":2: agent.gamma: expected a finite number, got 'a --- b'");
  gamma = 0.9;
  beta = 0.1;
  // the flag path: the same parser and the same words after the flag's name
  CHECK_THROWS_WITH(t.setFromText("run.trials", "-1", "--trials"),
                    "--trials (run.trials): expected a whole number from 0 to " +
                        std::string("9223372036854775807, got '-1'"));
  CHECK_THROWS_WITH(t.setFromText("run.seed", "-1", "--seed"),
                    "--seed (run.seed): expected a whole number from 0 to " +
                        std::string("18446744073709551615, got '-1'"));
  CHECK(seed == 1);
  t.setFromText("run.seed", "18446744073709551615", "--seed");
  CHECK(seed == UINT64_MAX);
  t.setFromText("run.trials", "12", "--trials");
  CHECK(trials == 12);
  { std::ofstream(f) << t.toYaml(); }  // the written config reads back exactly
  seed = 3;
  t.load(f.string());
  CHECK(seed == UINT64_MAX);
  fs::remove(f);
}

#ifdef AEGSBFN_PENDULUM_EXE
TEST_CASE("aegsbfn-pendulum: bad flags and configs exit non-zero and create no --out",
          "[programs][cli]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path out = freshDir("bad");
  CHECK(run(exe, "--trials 2 --no-such-flag --out " + out.string()) != 0);
  CHECK_FALSE(fs::exists(out));
  CHECK(run(exe, "--growth bogus --out " + out.string()) != 0);
  CHECK_FALSE(fs::exists(out));
  const fs::path cfg = freshDir("bad.yaml");
  { std::ofstream(cfg) << "agent:\n  gamma: 0.9\n  nope: 1\n"; }
  CHECK(run(exe, "--trials 2 --config " + cfg.string() + " --out " + out.string()) == 2);
  CHECK_FALSE(fs::exists(out));
  CHECK_THAT(runOutput(exe, "--trials 2 --config " + cfg.string()),
             Catch::Contains(cfg.string() + ":3: agent.nope: unknown key"));
  { std::ofstream(cfg) << "agent:\n  actor_shape: [1, 2]\n"; }  // 2 entries for a 3-D state
  CHECK(run(exe, "--trials 2 --config " + cfg.string() + " --out " + out.string()) == 2);
  CHECK_FALSE(fs::exists(out));
  { std::ofstream(cfg) << "agent:\n  actor_lambda: 1.5\n"; }  // outside [0, 1]
  CHECK_THAT(runOutput(exe, "--trials 2 --config " + cfg.string() + " --out " + out.string()),
             Catch::Contains("agent.actor_lambda"));
  CHECK_FALSE(fs::exists(out));
  { std::ofstream(cfg) << "agent:\n  actor_weight_bound: -1\n"; }  // a bound must be >= 0
  CHECK_THAT(runOutput(exe, "--trials 2 --config " + cfg.string() + " --out " + out.string()),
             Catch::Contains("agent.actor_weight_bound must be finite and >= 0"));
  CHECK_FALSE(fs::exists(out));
  { std::ofstream(cfg) << "agent:\n  gamma: 1.5\n"; }
  CHECK_THAT(runOutput(exe, "--trials 2 --config " + cfg.string() + " --out " + out.string()),
             Catch::Contains("gamma"));
  CHECK_FALSE(fs::exists(out));
  CHECK(run(exe, "--help") == 0);
  fs::remove(cfg);
}

TEST_CASE("aegsbfn-pendulum: a short run writes every output, same seed, same rows",
          "[programs][cli]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path a = freshDir("runA"), b = freshDir("runB"), c = freshDir("runC");
  REQUIRE(run(exe, "--seed 7 --trials 5 --eval 3 --out " + a.string()) == 0);
  REQUIRE(run(exe, "--seed 7 --trials 5 --eval 3 --out " + b.string()) == 0);
  REQUIRE(run(exe, "--seed 8 --trials 5 --eval 3 --out " + c.string()) == 0);
  for (const char* f : {"monitor.csv", "config.yaml", "summary.json"}) CHECK(fs::exists(a / f));
  const YAML::Node s = YAML::LoadFile((a / "summary.json").string());  // JSON is YAML
  CHECK(s["task"].as<std::string>() == "Pendulum-v1");
  CHECK(s["growth"].as<std::string>() == "ae");
  CHECK(s["seed"].as<int>() == 7);
  CHECK(s["trials"].as<int>() == 5);
  CHECK(s["steps"].as<int>() == 1000);
  CHECK(s["first_success_trial"].IsDefined());
  CHECK(s["successes"].as<int>() >= 0);
  CHECK(std::isfinite(s["eval_mean_return"].as<double>()));
  CHECK(s["eval_std_return"].as<double>() >= 0.0);
  CHECK(s["actor_units"].as<int>() > 0);
  CHECK(s["critic_units"].as<int>() > 0);
  CHECK(s["wall_seconds"].as<double>() >= 0.0);
  std::ifstream monitor(a / "monitor.csv");
  std::string first, header;
  std::getline(monitor, first);
  std::getline(monitor, header);
  CHECK_THAT(first, Catch::StartsWith("#{\"t_start\": ") &&
                        Catch::Contains("\"env_id\": \"Pendulum-v1\"}"));
  CHECK(header == "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations");
  const auto rowsA = monitorRowsWithoutTime(a / "monitor.csv");
  CHECK(rowsA.size() == 5);
  CHECK(rowsA == monitorRowsWithoutTime(b / "monitor.csv"));
  CHECK(rowsA != monitorRowsWithoutTime(c / "monitor.csv"));
  // The resolved config repeats the run; an --out holding a run is refused.
  const fs::path d = freshDir("runD");
  REQUIRE(run(exe, "--config " + (a / "config.yaml").string() + " --out " + d.string()) == 0);
  CHECK(rowsA == monitorRowsWithoutTime(d / "monitor.csv"));
  CHECK(run(exe, "--trials 1 --out " + a.string()) == 2);
  CHECK(rowsA == monitorRowsWithoutTime(a / "monitor.csv"));
  for (const auto& p : {a, b, c, d}) fs::remove_all(p);
}

TEST_CASE("aegsbfn-pendulum: --resume from a checkpoint repeats the uninterrupted run",
          "[programs][cli]") {
  // The actor trace (agent.actor_lambda, one of the learner's parameters that
  // AgentConfig builds from the config) must carry over: the resumed trials and the greedy
  // evaluation equal those of the run that was not interrupted.
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path a = freshDir("resumeA");
  REQUIRE(run(exe, "--seed 3 --trials 10 --eval 2 --checkpoint-every 5 --out " + a.string()) == 0);
  const fs::path ckpt = a / "checkpoints" / "checkpoint-0000000005.aegc";
  REQUIRE(fs::exists(ckpt));
  const auto rows = monitorRowsWithoutTime(a / "monitor.csv");
  REQUIRE(rows.size() == 10);
  const double straight =
      YAML::LoadFile((a / "summary.json").string())["eval_mean_return"].as<double>();
  REQUIRE(run(exe, "--config " + (a / "config.yaml").string() + " --resume " + ckpt.string() +
                       " --out " + a.string()) == 0);
  CHECK(monitorRowsWithoutTime(a / "monitor.csv") == rows);
  const YAML::Node s = YAML::LoadFile((a / "summary.json").string());
  CHECK(s["trials"].as<int>() == 10);
  CHECK(s["eval_mean_return"].as<double>() == straight);
  fs::remove_all(a);
}
#endif

namespace {

// A task that refuses the first action of some trials, as a task refuses an
// action holding a NaN (the agent's actions are finite, so the refusal is
// drawn from the trial's reset stream: the same trials in a resumed run).
class RefusingTask {
 public:
  using State = Eigen::Matrix<double, 1, 1>;
  using Action = Eigen::Matrix<double, 1, 1>;
  State reset(RandomStream& rng) {
    refuse_ = rng.uniform() < 0.4;
    refused_ = false;
    steps_ = 0;
    return State::Zero();
  }
  Transition<State> step(const Action& u) {
    ++steps_;
    if (refuse_) {
      refused_ = true;
      return refusedActionTransition(State(State::Zero()), -1.0);
    }
    Transition<State> tr;
    tr.next = State(u);
    tr.reward = -std::abs(u[0]);
    tr.truncated = steps_ >= 5;
    return tr;
  }
  [[nodiscard]] bool nonFiniteAction() const noexcept { return refused_; }

 private:
  bool refuse_ = false, refused_ = false;
  int steps_ = 0;
};

struct RefusingSetup {
  using TaskType = RefusingTask;
  using Noise = WhiteGaussianNoise;
  static constexpr int StateDim = 1;
  static constexpr int ActionDim = 1;
  static constexpr const char* program = "refusing-task";
  static constexpr const char* summary = "a test task that refuses some actions";
  AgentConfig agent;
  RunConfig run;
  Noise::Params noise;
  void declare(ParameterTable&) {}
  [[nodiscard]] RefusingTask makeTask() const { return {}; }
};

// The trials the task refused, drawn as RefusingTask::reset draws them.
std::uint64_t refusedTrials(std::uint64_t seed, std::uint64_t trials) {
  const RandomStream root(seed, kTaskResetStream);
  std::uint64_t n = 0;
  for (std::uint64_t k = 0; k < trials; ++k) {
    RandomStream rng = root.split(k);
    n += rng.uniform() < 0.4 ? 1 : 0;
  }
  return n;
}

int runRefusing(const std::vector<std::string>& args) {
  std::vector<std::string> all{"refusing-task"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  std::ostringstream sink;  // summary.json on stdout
  std::streambuf* old = std::cout.rdbuf(sink.rdbuf());
  const int status = runLearningProgram<RefusingSetup>(int(argv.size()), argv.data());
  std::cout.rdbuf(old);
  return status;
}

}  // namespace

TEST_CASE("Learning programs: trials a task ends on a refused action are counted across resumes",
          "[programs][cli]") {
  const std::uint64_t expected = refusedTrials(4, 12);
  REQUIRE(expected > 0);
  REQUIRE(expected < 12);
  REQUIRE(refusedTrials(4, 4) > 0);  // the resume from trial 4 has a count to carry
  const fs::path a = freshDir("refusing");
  REQUIRE(runRefusing({"--seed", "4", "--trials", "12", "--eval", "0", "--checkpoint-every", "4",
                       "--out", a.string()}) == 0);
  CHECK(YAML::LoadFile((a / "summary.json").string())["non_finite_action_trials"]
            .as<std::uint64_t>() == expected);
  const fs::path ckpt = a / "checkpoints" / "checkpoint-0000000004.aegc";
  REQUIRE(fs::exists(ckpt));
  REQUIRE(runRefusing({"--config", (a / "config.yaml").string(), "--resume", ckpt.string(), "--out",
                       a.string()}) == 0);
  const YAML::Node s = YAML::LoadFile((a / "summary.json").string());
  CHECK(s["trials"].as<int>() == 12);
  CHECK(s["non_finite_action_trials"].as<std::uint64_t>() == expected);
  CHECK(s["actor_refused_allocations"].as<std::uint64_t>() == 0);
  fs::remove_all(a);
}

#ifdef AEGSBFN_MOUNTAINCAR_EXE
TEST_CASE("aegsbfn-mountaincar: 30 seeded trials reach the goal", "[programs][learning]") {
  const fs::path out = freshDir("mc");
  REQUIRE(run(AEGSBFN_MOUNTAINCAR_EXE, "--seed 1 --trials 30 --eval 0 --out " + out.string()) == 0);
  const YAML::Node s = YAML::LoadFile((out / "summary.json").string());
  CHECK(s["successes"].as<int>() > 0);
  CHECK_FALSE(s["first_success_trial"].IsNull());
  fs::remove_all(out);
}
#endif

namespace {
using SettlingAgent = ActorCritic<2, 1, AGsbfnGrowth, AGsbfnGrowth, ValueScaledLowPassNoise>;

/// An agent that has finished `trials` trials (its counters say so).
SettlingAgent settlingAgent(std::uint64_t trials) {
  ActorCriticParams p;
  p.actor.uMax = {1.0};
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  SettlingAgent a(p, SettlingAgent::ActorNetwork(shape), SettlingAgent::CriticNetwork(shape), {},
                  {}, {.lowPass = {.sigma = 0.3}}, RandomStream(1));
  ActorCriticCounters c;
  c.trials = trials;
  a.restoreCounters(c);
  return a;
}
}  // namespace

TEST_CASE(
    "SettlingRun: a resume records settle-greedy.csv up to the checkpoint's trial and cuts the "
    "rest, a torn last line is dropped, a bad line is named, and off writes nothing",
    "[programs][settling]") {
  const fs::path dir = freshDir("settling-run");
  fs::create_directories(dir);
  const fs::path log = dir / SettlingRun::kLogFile;
  const SettlingConfig config{.settle = {.window = 4, .floor = 0.2}, .greedyEvery = 5};

  // five greedy episodes logged, the checkpoint at trial 20: four of them count
  std::ofstream(log) << "5,1\n10,0\n15,1\n20,1\n25,1\n";
  SettlingAgent a = settlingAgent(20);
  SettlingRun r;
  r.begin(config, a, dir);
  CHECK(r.scale() == Approx(1.0 - 0.8 * 3.0 / 4.0));  // oracle: S = 3 of the window of 4
  CHECK(a.noise().trialScale() == r.scale());
  {
    std::ifstream in(log);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text == "5,1\n10,0\n15,1\n20,1\n");
  }

  // a line torn by a kill is dropped; one inside the file is an error naming it
  std::ofstream(log, std::ios::trunc) << "5,1\n10,0\n15,";
  SettlingAgent b = settlingAgent(15);
  SettlingRun torn;
  torn.begin(config, b, dir);
  CHECK(torn.scale() == Approx(1.0 - 0.8 * 1.0 / 4.0));
  std::ofstream(log, std::ios::trunc) << "5,1\n10,x\n15,1\n";
  SettlingAgent c = settlingAgent(15);
  SettlingRun bad;
  CHECK_THROWS_WITH(bad.begin(config, c, dir),
                    Catch::Contains(log.string() + ":2: expected \"trial,0|1\", got '10,x'"));

  // off (floor 1): scale 1, the agent's noise untouched, no log opened
  fs::remove(log);
  SettlingAgent d = settlingAgent(15);
  SettlingRun off;
  off.begin(SettlingConfig{}, d, dir);
  CHECK_FALSE(off.enabled());
  CHECK(off.scale() == 1.0);
  CHECK(d.noise().trialScale() == 1.0);
  CHECK_FALSE(fs::exists(log));
  SettlingConfig negative;
  negative.greedyEvery = -1;
  CHECK_THROWS_WITH(off.begin(negative, d, dir),
                    Catch::Contains("noise.settle_greedy_every must be >= 0, got -1"));
  fs::remove_all(dir);
}

TEST_CASE(
    "SettlingRun: the stop rule counts the greedy checks that succeeded in a row, rebuilt "
    "from settle-greedy.csv on a resume, and needs the greedy settling",
    "[programs][settling]") {
  const fs::path dir = freshDir("settling-stop");
  fs::create_directories(dir);
  const fs::path log = dir / SettlingRun::kLogFile;
  auto resumedAt = [&](std::uint64_t trial, std::int64_t stopWhenKept) {
    std::ofstream(log, std::ios::trunc) << "5,1\n10,0\n15,1\n20,1\n25,0\n";
    SettlingAgent a = settlingAgent(trial);
    SettlingRun r;
    r.begin({.settle = {.window = 4, .floor = 0.0}, .greedyEvery = 5, .stopWhenKept = stopWhenKept},
            a, dir);
    return r;
  };
  // at trial 20 the last two episodes stood (15, 20); the failure at 10 reset the count
  const SettlingRun two = resumedAt(20, 2);
  CHECK(two.keptChecks() == 2);
  CHECK(two.kept());
  const SettlingRun three = resumedAt(20, 3);
  CHECK(three.keptChecks() == 2);
  CHECK_FALSE(three.kept());
  CHECK(three.mayStopAfter(25));        // a third success there would stop
  CHECK_FALSE(three.mayStopAfter(24));  // no greedy episode after trial 24
  // at trial 25 the episode there fell: the count starts again
  const SettlingRun fell = resumedAt(25, 1);
  CHECK(fell.keptChecks() == 0);
  CHECK_FALSE(fell.kept());
  CHECK(fell.mayStopAfter(30));
  // off (0): never kept, whatever stood
  const SettlingRun off = resumedAt(20, 0);
  CHECK(off.keptChecks() == 2);
  CHECK_FALSE(off.kept());
  CHECK_FALSE(off.mayStopAfter(25));

  // the rule counts greedy episodes: without them it is refused, named
  SettlingAgent b = settlingAgent(0);
  SettlingRun r;
  const SettlingConfig learningTrials{.settle = {.window = 4, .floor = 0.0}, .stopWhenKept = 3};
  CHECK_THROWS_WITH(r.begin(learningTrials, b, dir),
                    Catch::Contains("run.stop_when_kept = 3 counts the greedy settling checks: "
                                    "it needs noise.settle_greedy_every > 0 and "
                                    "noise.settle_floor < 1"));
  const SettlingConfig settlingOff{.greedyEvery = 5, .stopWhenKept = 3};  // floor 1
  CHECK_THROWS_WITH(r.begin(settlingOff, b, dir), Catch::Contains("run.stop_when_kept = 3"));
  const SettlingConfig negative{
      .settle = {.window = 4, .floor = 0.0}, .greedyEvery = 5, .stopWhenKept = -1};
  CHECK_THROWS_WITH(
      r.begin(negative, b, dir),
      Catch::Contains("run.stop_when_kept must be >= 0 (0: never stop early), got -1"));
  fs::remove_all(dir);
}

namespace {
aegsbfn::EvalResult outcomes(std::vector<bool> flags) {
  aegsbfn::EvalResult r;
  r.episodes = std::int64_t(flags.size());
  for (const bool ok : flags) r.successes += ok ? 1 : 0;
  r.succeeded = std::move(flags);
  return r;
}
}  // namespace

TEST_CASE(
    "SettlingRun with noise.settle_check_starts C: each check is the learning start's episode "
    "and C perturbed ones, logged a line each, and the window and the stop rule count whole checks",
    "[programs][settling]") {
  const fs::path dir = freshDir("settling-checks");
  fs::create_directories(dir);
  const fs::path log = dir / SettlingRun::kLogFile;
  const SettlingConfig config{
      .settle = {.window = 1, .floor = 0.0}, .greedyEvery = 5, .stopWhenKept = 2, .checkStarts = 2};
  CHECK(config.checkEpisodes() == 3);
  CHECK(config.outcomeParams().window == 3);

  // learning: after trial 5 a check whose second perturbed start falls
  SettlingAgent a = settlingAgent(0);
  SettlingRun r;
  r.begin(config, a, dir);
  aegsbfn::test::AlwaysSucceeds task;
  std::vector<std::pair<std::uint64_t, std::int64_t>> asked;
  std::vector<std::vector<bool>> perturbed{{true, false}, {true, true}, {true, true}};
  auto starts = [&](std::uint64_t trial, std::int64_t n) {
    asked.emplace_back(trial, n);
    return outcomes(perturbed.at(asked.size() - 1));
  };
  for (std::uint64_t t = 0; t < 15; ++t) {
    aegsbfn::TrialStats s;
    s.trial = t;
    r.afterTrial(a, task, s, 1, starts);
    if (t + 1 == 5) {
      CHECK(r.scale() == Approx(1.0 / 3.0));  // 2 of the check's 3 stood
      CHECK(r.keptChecks() == 0);
    }
    if (t + 1 == 10) {
      CHECK(r.scale() == 0.0);
      CHECK(r.keptChecks() == 1);
      CHECK_FALSE(r.kept());
      CHECK(r.mayStopAfter(15));
    }
  }
  CHECK(asked == std::vector<std::pair<std::uint64_t, std::int64_t>>{{5, 2}, {10, 2}, {15, 2}});
  CHECK(r.keptChecks() == 2);
  CHECK(r.kept());
  {
    std::ifstream in(log);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(text == "5,1\n5,1\n5,0\n10,1\n10,1\n10,1\n15,1\n15,1\n15,1\n");
  }

  // a resume at trial 10 rebuilds the same state from the log and cuts trial 15's lines
  SettlingAgent b = settlingAgent(10);
  SettlingRun resumed;
  resumed.begin(config, b, dir);
  CHECK(resumed.scale() == 0.0);
  CHECK(resumed.keptChecks() == 1);
  CHECK_FALSE(resumed.kept());

  // a program that returns the wrong number of outcomes is a logic error, named
  SettlingAgent c = settlingAgent(0);
  SettlingRun wrong;
  wrong.begin(config, c, std::nullopt);
  aegsbfn::TrialStats s;
  s.trial = 4;
  CHECK_THROWS_WITH(
      wrong.afterTrial(c, task, s, 1, [](std::uint64_t, std::int64_t) { return outcomes({true}); }),
      Catch::Contains("returned 1 outcomes, expected 2"));
  // the checks' perturbed starts need the greedy checks; a negative count is refused
  SettlingConfig noGreedy = config;
  noGreedy.greedyEvery = 0;
  noGreedy.stopWhenKept = 0;
  CHECK_THROWS_WITH(wrong.begin(noGreedy, c, std::nullopt),
                    Catch::Contains("noise.settle_check_starts = 2 joins the greedy settling "
                                    "checks: it needs noise.settle_greedy_every > 0"));
  SettlingConfig negative = config;
  negative.checkStarts = -1;
  CHECK_THROWS_WITH(wrong.begin(negative, c, std::nullopt),
                    Catch::Contains("noise.settle_check_starts must be >= 0, got -1"));
  fs::remove_all(dir);
}
