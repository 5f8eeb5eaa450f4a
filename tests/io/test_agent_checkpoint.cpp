#include <catch2/catch.hpp>

#include <csignal>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/io/checkpoint_directory.hpp"
#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/io/monitor_writer.hpp"
#include "agent_test_support.hpp"
#include "io_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using test::TestAgent;

namespace {

/// Trains `trials` trials and returns their monitor rows (t from the wall clock).
std::vector<io::MonitorRow> run(TestAgent& agent, Index trials, std::uint64_t seed,
                                io::MonitorWriter* log = nullptr) {
  MinimalTask task;
  std::vector<io::MonitorRow> rows;
  TrainOptions options;
  options.trials = trials;
  options.seed = seed;
  train(agent, task, options, [&](const TrialStats& s) {
    rows.push_back(test::monitorRow(s));
    if (log) {
      io::MonitorRow r = rows.back();
      r.t = log->elapsed();
      log->write(r);
    }
  });
  return rows;
}

std::vector<std::uint8_t> core(const TestAgent& a) {
  return io::checkpointCore(io::encodeAgentCheckpoint(a));
}

}  // namespace

TEST_CASE("agent checkpoint round trip is bit-identical", "[io][agent]") {
  const std::uint64_t seed = test::testSeed(101);
  TestAgent agent = test::makeTestAgent(seed);
  run(agent, 6, seed);
  REQUIRE(agent.actorNetwork().units() > 1);
  REQUIRE(agent.criticNetwork().units() > 1);
  const auto bytes = io::encodeAgentCheckpoint(agent, 12.5);
  TestAgent loaded = test::makeTestAgent(seed + 1);  // different rng and no units
  io::decodeAgentCheckpoint(bytes, "mem", loaded);
  CHECK(core(loaded) == io::checkpointCore(bytes));
  CHECK(loaded.counters() == agent.counters());
  CHECK(loaded.rng() == agent.rng());
  CHECK(loaded.actorGrowth().state() == agent.actorGrowth().state());
  CHECK(loaded.criticGrowth().state() == agent.criticGrowth().state());
  CHECK(loaded.noise().state() == agent.noise().state());
  RandomStream rng(seed);
  int mismatches = 0;
  for (int k = 0; k < 100; ++k) {
    const TestAgent::StateVector s(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
    const TestAgent::ActionVector ua = agent.greedyAction(s), ub = loaded.greedyAction(s);
    mismatches += !(ua.array() == ub.array()).all() || agent.value(s) != loaded.value(s);
  }
  CHECK(mismatches == 0);
  const io::Checkpoint c = io::decodeCheckpoint(bytes, "mem");
  CHECK(c.header.algorithm == "actor-critic/ae-gsbfn+ae-gsbfn/low-pass");
  CHECK(c.header.trials == 6);
  CHECK(c.header.steps == agent.counters().steps);
  CHECK(c.infoValue("wall_seconds") == "12.5");
  CHECK(c.header.hyperParameters.front() == io::NamedValue{"gamma", 0.95});
}

TEST_CASE("resume: N + checkpoint + fresh process + N equals 2N straight", "[io][agent][resume]") {
  const std::uint64_t seed = test::testSeed(202);
  constexpr Index n = 8;
  test::ScratchDir dir("resume");

  // Straight: 2N trials.
  TestAgent straight = test::makeTestAgent(seed);
  const auto straightRows = run(straight, 2 * n, seed);
  const auto straightCore = core(straight);

  // First half, with a monitor log and a rolling checkpoint directory.
  {
    TestAgent first = test::makeTestAgent(seed);
    io::MonitorWriter log(dir / "monitor.csv", "MinimalTask");
    run(first, n, seed, &log);
    io::CheckpointDirectory ckpts(dir / "ckpt");
    ckpts.save(first.counters().trials, io::encodeAgentCheckpoint(first, 1.0));
    run(first, 2, seed, &log);  // trials after the checkpoint, lost in a "crash"
  }

  // Second half in a fresh process: find the checkpoint, load, cut the log back, train N.
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    int code = 0;
    try {
      const auto latest = io::findLatestValidCheckpoint(dir / "ckpt");
      if (!latest) ::_exit(3);
      TestAgent resumed = test::makeTestAgent(seed);
      io::loadAgentCheckpoint(*latest, resumed);
      const io::MonitorLog kept =
          io::truncateMonitor(dir / "monitor.csv", resumed.counters().trials);
      auto log = io::MonitorWriter::append(dir / "monitor.csv", kept.tStart);
      run(resumed, n, seed, &log);
      io::saveAgentCheckpoint(dir / "final.aegc", resumed, 2.0);
    } catch (...) {
      code = 4;
    }
    ::_exit(code);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);

  const io::MonitorLog log = io::readMonitor(dir / "monitor.csv");
  REQUIRE(log.rows.size() == straightRows.size());
  for (std::size_t k = 0; k < log.rows.size(); ++k) {
    INFO("trial " << k + 1);
    CHECK(io::sameExceptTime(log.rows[k], straightRows[k]));
  }
  CHECK(io::checkpointCore(io::readFileBytes(dir / "final.aegc")) == straightCore);
  // Deterministic, not constant: the trials differ from one another.
  CHECK(straightRows.front().r != straightRows.back().r);
}

TEST_CASE("TrialStats after a resume equal the straight run's (minus wall time)",
          "[io][agent][resume]") {
  const std::uint64_t seed = test::testSeed(303);
  MinimalTask task;
  TrainOptions options;
  options.seed = seed;
  std::vector<TrialStats> a, b;
  const auto collect = [](std::vector<TrialStats>& out) {
    return [&out](const TrialStats& s) { out.push_back(s); };
  };
  TestAgent straight = test::makeTestAgent(seed);
  options.trials = 10;
  train(straight, task, options, collect(a));
  TestAgent first = test::makeTestAgent(seed);
  options.trials = 5;
  train(first, task, options, collect(b));
  const auto bytes = io::encodeAgentCheckpoint(first);
  TestAgent second = test::makeTestAgent(seed);
  io::decodeAgentCheckpoint(bytes, "mem", second);
  train(second, task, options, collect(b));
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("trial " << k);
    CHECK(a[k].trial == b[k].trial);
    CHECK(a[k].trialReturn == b[k].trialReturn);
    CHECK(a[k].length == b[k].length);
    CHECK(a[k].success == b[k].success);
    CHECK(a[k].terminal == b[k].terminal);
    CHECK(a[k].truncated == b[k].truncated);
    CHECK(a[k].actorUnits == b[k].actorUnits);
    CHECK(a[k].criticUnits == b[k].criticUnits);
    CHECK(a[k].actorGrowth == b[k].actorGrowth);
    CHECK(a[k].criticGrowth == b[k].criticGrowth);
    CHECK(a[k].skippedUpdates == b[k].skippedUpdates);
    CHECK(a[k].totalSteps == b[k].totalSteps);
  }
  CHECK(core(straight) == core(second));
}

TEST_CASE("same seed gives the same checkpoint, another seed a different one", "[io][agent]") {
  TestAgent a = test::makeTestAgent(5), b = test::makeTestAgent(5), c = test::makeTestAgent(6);
  run(a, 4, 5);
  run(b, 4, 5);
  run(c, 4, 6);
  CHECK(core(a) == core(b));
  CHECK(core(a) != core(c));
}

TEST_CASE("agent load checks hyper-parameters and leaves the target on any error",
          "[io][agent][validation]") {
  TestAgent agent = test::makeTestAgent(7);
  run(agent, 3, 7);
  const auto bytes = io::encodeAgentCheckpoint(agent);
  TestAgent other = test::makeTestAgent(8, 0.9);  // gamma differs
  run(other, 1, 8);
  const auto before = core(other);
  try {
    io::decodeAgentCheckpoint(bytes, "ckpt.aegc", other);
    FAIL("loaded into an agent with another gamma");
  } catch (const io::CheckpointError& e) {
    CHECK(e.field() == "header.hyper_parameter 'gamma'");
    CHECK_THAT(e.problem(), Catch::StartsWith("the file has 0.95, the target agent has 0.9"));
  }
  CHECK(core(other) == before);

  // Truncation at every byte offset: a clean error each time, the target untouched.
  TestAgent target = test::makeTestAgent(7);
  run(target, 1, 9);
  const auto targetBefore = core(target);
  int errors = 0;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    try {
      io::decodeAgentCheckpoint(std::span(bytes).first(k), "cut", target);
    } catch (const io::CheckpointError&) {
      ++errors;
    }
  }
  CHECK(errors == int(bytes.size()));
  CHECK(core(target) == targetBefore);

  // A network checkpoint is not an agent checkpoint.
  CHECK_THROWS_WITH(
      io::decodeAgentCheckpoint(io::encodeNetworkCheckpoint(agent.criticNetwork()), "net", target),
      Catch::Contains("expected 'actor-critic/ae-gsbfn+ae-gsbfn/low-pass', got 'gsbfn-network'"));
}

TEST_CASE(
    "agent load: a file whose networks reserved another initial capacity loads, the target "
    "keeps its own and learns on bit for bit, and another max_units is refused",
    "[io][agent][validation]") {
  const std::uint64_t seed = test::testSeed(303);
  // capacity 2: the saved agent's networks reallocate while they grow
  TestAgent saved = test::makeTestAgent(seed, 0.95, {.maxUnits = 100000, .initialCapacity = 2});
  run(saved, 6, seed);
  REQUIRE(saved.actorNetwork().units() > 2);
  const auto bytes = io::encodeAgentCheckpoint(saved);
  TestAgent loaded = test::makeTestAgent(seed + 1);  // the default capacity, 128
  io::decodeAgentCheckpoint(bytes, "mem", loaded);
  CHECK(loaded.actorNetwork().params().initialCapacity == 128);
  CHECK(loaded.criticNetwork().params().initialCapacity == 128);
  CHECK(loaded.actorNetwork().units() == saved.actorNetwork().units());
  CHECK(loaded.counters() == saved.counters());
  // the same learning from here on, row for row
  const auto a = run(saved, 6, seed), b = run(loaded, 6, seed);
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("trial " << k + 1);
    CHECK(io::sameExceptTime(a[k], b[k]));
  }
  CHECK(loaded.actorNetwork().units() == saved.actorNetwork().units());

  // max_units is a setting of the agent, not a reservation
  TestAgent capped = test::makeTestAgent(seed, 0.95, {.maxUnits = 5000});
  const auto before = core(capped);
  try {
    io::decodeAgentCheckpoint(bytes, "ckpt.aegc", capped);
    FAIL("loaded into an agent with another max_units");
  } catch (const io::CheckpointError& e) {
    CHECK(e.field() == "header.hyper_parameter 'actor_network.max_units'");
    CHECK_THAT(e.problem(), Catch::StartsWith("the file has 1e+05, the target agent has 5000"));
  }
  CHECK(core(capped) == before);
}

TEST_CASE("agent save is refused inside a trial and with a non-finite parameter", "[io][agent]") {
  test::ScratchDir dir("agent-refuse");
  TestAgent agent = test::makeTestAgent(9);
  run(agent, 2, 9);
  const auto path = dir / "a.aegc";
  io::saveAgentCheckpoint(path, agent);
  const auto old = io::readFileBytes(path);
  agent.beginTrial(TestAgent::StateVector(0.1, 0.0));
  CHECK_THROWS_WITH(io::saveAgentCheckpoint(path, agent), Catch::Contains("inside a trial"));
  (void)agent.act(TestAgent::StateVector(0.1, 0.0));
  agent.learn(0.0, TestAgent::StateVector(0.1, 0.0), true, false);
  REQUIRE_FALSE(agent.inTrial());
  agent.criticNetwork().weights(0)(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(
      io::saveAgentCheckpoint(path, agent),
      Catch::Contains("critic.unit[0].weights[0] = nan") && Catch::Contains("refusing to save"));
  CHECK(io::readFileBytes(path) == old);
  CHECK(dir.files() == std::vector<std::string>{"a.aegc"});
}
