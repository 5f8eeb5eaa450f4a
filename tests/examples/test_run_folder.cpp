// Tests of the run-folder contract of the learning programs (docs/cli.md,
// "The run folder"): --resume continues only the same run, every summary
// counter and every CSV of a resumed run equals the straight run's, one writer
// per folder (flock), a torn last line is cut back, retention keeps 5
// checkpoints, and a refused start changes nothing in --out.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include "aegsbfn/io/checkpoint_directory.hpp"
#include "common/run_identity.hpp"
#include "common/startup_note.hpp"

namespace fs = std::filesystem;
using namespace aegsbfn;
using namespace aegsbfn::examples;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("aegsbfn-rf-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

std::string readText(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Exit status and stderr of `exe args`.
struct Result {
  int status = -1;
  std::string err;
};
Result runProgram(const std::string& exe, const std::string& args) {
  const fs::path f = freshDir("stderr");
  const int raw = std::system((exe + " " + args + " >/dev/null 2>" + f.string()).c_str());
  Result r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readText(f)};
  fs::remove(f);
  return r;
}

/// Starts `exe args` in the background (the shell execs it: the PID is the program's).
pid_t startProgram(const std::string& exe, const std::string& args) {
  const std::string cmd = "exec " + exe + " " + args + " >/dev/null 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// Every file of a folder (relative path -> bytes).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = readText(e.path());
  return out;
}

/// A CSV's lines with the given 0-based columns blanked (wall-clock fields).
std::vector<std::string> csvWithout(const fs::path& file, std::set<std::size_t> blank,
                                    std::size_t skipLines = 0) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (n++ < skipLines) continue;
    std::stringstream ss(line);
    std::string cell, joined;
    for (std::size_t k = 0; std::getline(ss, cell, ','); ++k)
      joined += (blank.count(k) ? std::string() : cell) + ",";
    rows.push_back(joined);
  }
  return rows;
}

/// summary.json without wall_seconds, as key -> text.
std::map<std::string, std::string> summaryWithoutClock(const fs::path& file) {
  const YAML::Node s = YAML::LoadFile(file.string());  // JSON is YAML
  std::map<std::string, std::string> out;
  for (const auto& kv : s)
    if (kv.first.Scalar() != "wall_seconds")
      out[kv.first.Scalar()] = kv.second.IsNull() ? "null" : kv.second.Scalar();
  return out;
}

/// Every output of a run folder a resumed run must repeat: summary.json but
/// its clock, monitor.csv but its t column and first line, every other CSV.
struct RunOutputs {
  std::map<std::string, std::string> summary;
  std::vector<std::string> monitor;
  std::map<std::string, std::string> otherCsv;
  bool operator==(const RunOutputs&) const = default;
};
RunOutputs outputsOf(const fs::path& dir) {
  RunOutputs o;
  o.summary = summaryWithoutClock(dir / "summary.json");
  o.monitor = csvWithout(dir / "monitor.csv", {2}, 1);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.ends_with(".csv") && name != "monitor.csv") o.otherCsv[name] = readText(e.path());
  }
  return o;
}

/// Copies a straight run's folder as it was right after trial k: the later
/// outputs that a run killed then would not have are removed, and a torn
/// (half-written) line is left at the end of monitor.csv and trials.csv.
void folderAtTrial(const fs::path& straight, const fs::path& copy, std::uint64_t k) {
  fs::copy(straight, copy, fs::copy_options::recursive);
  fs::remove(copy / "summary.json");
  for (const auto& e : fs::directory_iterator(copy)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("trajectory-trial-") && std::stoull(name.substr(17, 5)) > k)
      fs::remove(e.path());
  }
  std::ofstream(copy / "monitor.csv", std::ios::app) << "-12.5,20";
  if (fs::exists(copy / "trials.csv")) std::ofstream(copy / "trials.csv", std::ios::app) << "9,fe";
}

std::string checkpointName(std::uint64_t k) {
  std::string digits = std::to_string(k);
  return "checkpoint-" + std::string(10 - digits.size(), '0') + digits + ".aegc";
}

/// The resume property on one program: from every checkpoint of a straight
/// run (each kept, as a folder cut at its trial), the resumed run's outputs
/// equal the straight run's.
void checkResumeFromEveryCheckpoint(const std::string& exe, const std::string& args,
                                    std::uint64_t trials, const std::string& tag) {
  const fs::path straight = freshDir(tag + "-straight");
  REQUIRE(runProgram(exe, args + " --trials " + std::to_string(trials) +
                              " --checkpoint-every 1 --out " + straight.string())
              .status == 0);
  const RunOutputs want = outputsOf(straight);
  REQUIRE(want.monitor.size() == trials + 1);  // header and rows
  for (std::uint64_t k = 1; k <= trials; ++k) {
    INFO(tag << ": resumed from the checkpoint of trial " << k);
    const fs::path copy = freshDir(tag + "-at-" + std::to_string(k));
    folderAtTrial(straight, copy, k);
    const Result r =
        runProgram(exe, "--resume " + (copy / "checkpoints" / checkpointName(k)).string() +
                            " --out " + copy.string());
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(outputsOf(copy) == want);
    fs::remove_all(copy);
  }
  fs::remove_all(straight);
}

}  // namespace

TEST_CASE(
    "run identity: every parameter, the model files' content, the version, and the differences "
    "named",
    "[programs][run-folder]") {
  ParameterTable table;
  double gamma = 0.9;
  std::uint64_t seed = 1;
  std::int64_t trials = 10;
  table.add("agent.gamma", &gamma, "g");
  table.add("run.seed", &seed, "s");
  table.add("run.trials", &trials, "t");
  const fs::path model = freshDir("model.urdf");
  std::ofstream(model) << "<robot name='r'/>\n";
  const RunIdentity a = makeRunIdentity("prog", "Task-v0", table, {model.string()});
  CHECK(a.value("program") == "prog");
  CHECK(a.value("task") == "Task-v0");
  CHECK(a.value("library_version") == AEGSBFN_VERSION_STRING);
  CHECK(a.value("agent.gamma") == "0.90000000000000002");  // 17 digits: the exact double
  CHECK(a.value("run.seed") == "1");
  REQUIRE(a.value("model_file[0]"));
  CHECK_THAT(*a.value("model_file[0]"), Catch::Contains("size 18 bytes, fnv1a64 "));
  CHECK(identityDifferences(a, "A", a, "B").empty());

  std::ofstream(model) << "<robot name='s'/>\n";  // same size, other content
  gamma = 0.95;
  seed = 2;
  trials = 20;  // run.trials: compared by the resume's own rule, not here
  const RunIdentity b = makeRunIdentity("prog", "Task-v0", table, {model.string()});
  const auto d = identityDifferences(a, "the checkpoint", b, "the folder");
  REQUIRE(d.size() == 3);
  CHECK(d[0] ==
        "  agent.gamma: the checkpoint has 0.90000000000000002, the folder has "
        "0.94999999999999996");
  CHECK(d[1] == "  run.seed: the checkpoint has 1, the folder has 2");
  CHECK_THAT(d[2], Catch::StartsWith("  model_file[0]: the checkpoint has "));

  // The identity rides in the checkpoint's info block: the core is untouched.
  const fs::path ckptDir = freshDir("ckpt");
  io::Checkpoint c;
  c.header.algorithm = "test";
  c.header.stateDim = 1;
  c.header.actionDim = 1;
  const std::vector<std::uint8_t> bytes = io::encodeCheckpoint(c);
  const std::vector<std::uint8_t> tagged = withRunIdentity(bytes, a, {{"target_clamps", 17}});
  CHECK(io::checkpointCore(tagged) == io::checkpointCore(bytes));
  const CheckpointRunInfo info = readCheckpointRunInfo(tagged, "x.aegc");
  CHECK(info.identity.entries == a.entries);
  CHECK(info.counters == std::map<std::string, std::uint64_t>{{"target_clamps", 17}});
  fs::remove(model);
}

TEST_CASE("StartupNote: a start-up step over a second is announced on stderr, a quick one is not",
          "[programs][run-folder]") {
  const fs::path log = freshDir("note.txt");
  const int saved = ::dup(2);
  REQUIRE(saved >= 0);
  std::FILE* f = std::fopen(log.c_str(), "w");
  REQUIRE(f != nullptr);
  ::dup2(::fileno(f), 2);
  { StartupNote quick("prog", "a quick step"); }
  {
    StartupNote slow("prog", "building the task (task.*)");
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(f);
  const std::string text = readText(log);
  CHECK_THAT(text, Catch::StartsWith("prog: building the task (task.*) ...\n"
                                     "prog: building the task (task.*) done in 1."));
  CHECK_THAT(text, !Catch::Contains("quick"));
  fs::remove(log);
}

#ifdef AEGSBFN_PENDULUM_EXE
TEST_CASE(
    "aegsbfn-pendulum: --resume refuses another run, other parameters and fewer trials, "
    "naming each, and changes nothing",
    "[programs][run-folder]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path a = freshDir("idA"), b = freshDir("idB"), cfg = freshDir("id.yaml");
  REQUIRE(runProgram(exe, "--seed 1 --trials 6 --eval 1 --checkpoint-every 3 --out " + a.string())
              .status == 0);
  REQUIRE(runProgram(exe, "--seed 2 --trials 6 --eval 1 --checkpoint-every 3 --out " + b.string())
              .status == 0);
  const std::string ckptA = (a / "checkpoints" / checkpointName(3)).string();
  const std::string ckptB = (b / "checkpoints" / checkpointName(3)).string();
  CHECK_THAT(
      readText(a / "run-identity.txt"),
      Catch::Contains("program = aegsbfn-pendulum\ntask = Pendulum-v1\nlibrary_version = ") &&
          Catch::Contains("\nrun.seed = 1\n") && Catch::Contains("\ntask.max_steps = 200\n"));
  const auto before = snapshot(a);

  // a checkpoint of the seed-2 run into the seed-1 folder
  Result r = runProgram(exe, "--resume " + ckptB + " --out " + a.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("is a checkpoint of another run than " + a.string()) &&
                        Catch::Contains("run.seed: the checkpoint has 2, " +
                                        (a / "run-identity.txt").string() + " has 1"));
  // this invocation's --seed, --config and --eval differ from the folder's run
  { std::ofstream(cfg) << "task:\n  max_steps: 150\n"; }
  r = runProgram(exe, "--resume " + ckptA + " --out " + a.string() +
                          " --seed 7 --eval 3 --config " + cfg.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("run.seed: this invocation has 7") &&
                        Catch::Contains("task.max_steps: this invocation has 150") &&
                        Catch::Contains("run.eval: this invocation has 3"));
  // --eval-every shapes evaluations.csv and the best checkpoint
  r = runProgram(exe, "--resume " + ckptA + " --out " + a.string() + " --eval-every 2");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("eval_every: this invocation has 2"));
  // fewer trials than the checkpoint; other trials without --extend-trials
  r = runProgram(exe, "--resume " + ckptA + " --out " + a.string() + " --trials 2");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("run.trials (--trials) = 2 is below the checkpoint's trial 3"));
  r = runProgram(exe, "--resume " + ckptA + " --out " + a.string() + " --trials 9");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("the run in " + a.string() + " has 6; pass --extend-trials"));
  r = runProgram(exe, "--extend-trials --trials 9 --out " + freshDir("idC").string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--extend-trials needs --resume"));
  CHECK(before == snapshot(a));  // nothing changed by the refused starts
  // a folder without its identity is not resumed
  const fs::path noId = freshDir("idNone");
  fs::copy(a, noId, fs::copy_options::recursive);
  fs::remove(noId / "run-identity.txt");
  r = runProgram(exe, "--resume " + ckptA + " --out " + noId.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("holds no run-identity.txt"));
  fs::remove_all(noId);

  // --extend-trials: the run goes on to 9 trials, as a straight 9-trial run
  const fs::path straight9 = freshDir("id9");
  REQUIRE(runProgram(exe, "--seed 1 --trials 9 --eval 1 --out " + straight9.string()).status == 0);
  r = runProgram(exe, "--resume " + ckptA + " --out " + a.string() + " --trials 9 --extend-trials");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(csvWithout(a / "monitor.csv", {2}, 1) == csvWithout(straight9 / "monitor.csv", {2}, 1));
  CHECK(summaryWithoutClock(a / "summary.json") == summaryWithoutClock(straight9 / "summary.json"));
  CHECK_THAT(readText(a / "run-identity.txt"), Catch::Contains("\nrun.trials = 9\n"));
  CHECK(YAML::LoadFile((a / "config.yaml").string())["run"]["trials"].as<int>() == 9);
  for (const auto& p : {a, b, straight9, cfg}) fs::remove_all(p);
}

TEST_CASE(
    "aegsbfn-pendulum: resuming from every checkpoint gives the straight run's "
    "summary.json and monitor.csv, torn last line included",
    "[programs][run-folder]") {
  checkResumeFromEveryCheckpoint(AEGSBFN_PENDULUM_EXE, "--seed 4 --eval 2", 5, "pendulum");
}

TEST_CASE(
    "aegsbfn-pendulum: --resume latest takes the newest numbered checkpoint that validates, "
    "skipping a damaged one and the best one",
    "[programs][run-folder]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path straight = freshDir("latest-straight");
  REQUIRE(runProgram(exe,
                     "--seed 5 --trials 6 --eval 1 --checkpoint-every 2 --eval-every 2 "
                     "--out " +
                         straight.string())
              .status == 0);
  REQUIRE(fs::exists(straight / "checkpoints" / "checkpoint-best.aegc"));
  const RunOutputs want = outputsOf(straight);
  // killed after trial 5: checkpoint 6 not yet written, checkpoint 4 damaged
  const fs::path copy = freshDir("latest-at-5");
  folderAtTrial(straight, copy, 5);
  fs::remove(copy / "checkpoints" / checkpointName(6));
  {
    std::fstream f(copy / "checkpoints" / checkpointName(4),
                   std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x5a');
  }
  Result r = runProgram(exe, "--resume latest --eval-every 2 --out " + copy.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.err,
             Catch::Contains("--resume latest: skipped ") && Catch::Contains(checkpointName(4)));
  CHECK(outputsOf(copy) == want);  // resumed from checkpoint 2
  // nothing to resume from, and no folder named
  const fs::path empty = freshDir("latest-empty");
  fs::create_directories(empty / "checkpoints");
  r = runProgram(exe, "--resume latest --out " + empty.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--resume latest: no numbered checkpoint in " +
                                    (empty / "checkpoints").string()));
  r = runProgram(exe, "--resume latest");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--resume latest needs --out"));
  for (const auto& p : {straight, copy, empty}) fs::remove_all(p);
}

/// Waits (up to 60 s) until a file exists.
static bool waitFor(const fs::path& file) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(file) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return fs::exists(file);
}

TEST_CASE(
    "aegsbfn-pendulum: one writer per run folder, a second exits 2 at once naming the "
    "holder's PID",
    "[programs][run-folder]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path dir = freshDir("locked");
  // The holder runs far longer than the test: it is killed at the end.
  const pid_t holder = startProgram(exe, "--trials 100000000 --eval 0 --out " + dir.string());
  REQUIRE(holder > 0);
  REQUIRE(waitFor(dir / "monitor.csv"));
  const auto before = std::chrono::steady_clock::now();
  const Result fresh = runProgram(exe, "--trials 3 --out " + dir.string());
  // (the lock is taken before the checkpoint is read: any existing file will do)
  const Result resume =
      runProgram(exe, "--resume " + (dir / "config.yaml").string() + " --out " + dir.string());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  ::kill(holder, SIGKILL);
  int status = 0;
  REQUIRE(::waitpid(holder, &status, 0) == holder);
  CHECK(WIFSIGNALED(status));  // it was still running
  const std::string named = " is in use by another run (PID " + std::to_string(holder) +
                            "); one program writes a run folder at a time";
  CHECK(fresh.status == 2);
  CHECK_THAT(fresh.err, Catch::Contains("--out " + dir.string() + named));
  CHECK(resume.status == 2);
  CHECK_THAT(resume.err, Catch::Contains("--out " + dir.string() + named));
  CHECK(seconds < 20.0);  // refused at once, not after waiting for the lock
  fs::remove_all(dir);
}

TEST_CASE(
    "aegsbfn-pendulum: a run killed with SIGKILL resumes from its newest valid checkpoint "
    "to the straight run's outputs",
    "[programs][run-folder]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path straight = freshDir("killStraight"), killed = freshDir("killed");
  const std::string args = "--seed 5 --trials 60 --eval 1 --checkpoint-every 1 --out ";
  REQUIRE(runProgram(exe, args + straight.string()).status == 0);
  const pid_t victim = startProgram(exe, args + killed.string());
  REQUIRE(victim > 0);
  REQUIRE(waitFor(killed / "checkpoints" / checkpointName(2)));
  ::kill(victim, SIGKILL);  // anywhere: inside a trial, a row or a checkpoint write
  int status = 0;
  REQUIRE(::waitpid(victim, &status, 0) == victim);
  const auto latest = io::findLatestValidCheckpoint(killed / "checkpoints");
  REQUIRE(latest);
  INFO("killed " << (WIFSIGNALED(status) ? "during the run" : "after it ended") << "; resumed from "
                 << latest->filename());
  const Result r = runProgram(exe, "--resume " + latest->string() + " --out " + killed.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(outputsOf(killed) == outputsOf(straight));
  fs::remove_all(straight);
  fs::remove_all(killed);
}

TEST_CASE("aegsbfn-pendulum: retention keeps the newest 5 checkpoints", "[programs][run-folder]") {
  const fs::path a = freshDir("keep");
  REQUIRE(runProgram(AEGSBFN_PENDULUM_EXE,
                     "--trials 8 --eval 0 --checkpoint-every 1 --out " + a.string())
              .status == 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(a / "checkpoints"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{checkpointName(4), checkpointName(5), checkpointName(6),
                                          checkpointName(7), checkpointName(8)});
  fs::remove_all(a);
}

TEST_CASE(
    "aegsbfn-pendulum: numbers, paths and sizes a user gets wrong exit 2 with a message "
    "naming the flag or key, and create no --out",
    "[programs][run-folder]") {
  const std::string exe = AEGSBFN_PENDULUM_EXE;
  const fs::path out = freshDir("badnum"), cfg = freshDir("badnum.yaml");
  struct Case {
    std::string flag, key, text, want;
  };
  const std::string maxI64 = "9223372036854775807";
  for (const Case& c : std::vector<Case>{
           {"--seed", "run.seed", "-1",
            "expected a whole number from 0 to 18446744073709551615, got '-1'"},
           {"--seed", "run.seed", "18446744073709551616",
            "expected a whole number from 0 to 18446744073709551615, got '18446744073709551616'"},
           {"--trials", "run.trials", "99999999999999999999",
            "expected a whole number from 0 to " + maxI64 + ", got '99999999999999999999'"},
           {"--trials", "run.trials", "-1",
            "expected a whole number from 0 to " + maxI64 + ", got '-1'"},
           {"--eval", "run.eval", "1e1",
            "expected a whole number from 0 to " + maxI64 + ", got '1e1'"},
       }) {
    INFO(c.flag << " " << c.text);
    const Result flag = runProgram(exe, c.flag + " " + c.text + " --out " + out.string());
    CHECK(flag.status == 2);
    CHECK_THAT(flag.err, Catch::Contains(c.flag + " (" + c.key + "): " + c.want));
    const auto dot = c.key.find('.');
    {
      std::ofstream(cfg) << c.key.substr(0, dot) << ":\n  " << c.key.substr(dot + 1) << ": "
                         << c.text << "\n";
    }
    const Result yaml = runProgram(exe, "--config " + cfg.string() + " --out " + out.string());
    CHECK(yaml.status == 2);
    CHECK_THAT(yaml.err, Catch::Contains(cfg.string() + ":2: " + c.key + ": " + c.want));
    CHECK_FALSE(fs::exists(out));
  }
  Result r = runProgram(exe, "--checkpoint-every -3 --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--checkpoint-every: expected a whole number from 0 to "));
  r = runProgram(exe, "--trials 1 --out ''");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--out: the folder name is empty"));
  r = runProgram(exe, "--trials 1 --out /proc/aegsbfn-no-such-dir/run");
  CHECK(r.status == 2);
  CHECK_THAT(r.err,
             Catch::Contains("--out /proc/aegsbfn-no-such-dir/run: cannot create the folder"));
  // A folder that exists but cannot hold files (root may "write" /proc).
  r = runProgram(exe, "--trials 1 --out /proc");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--out /proc: "));
  { std::ofstream(cfg) << "task:\n  max_steps: 2000000\n"; }
  r = runProgram(exe, "--config " + cfg.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("task.max_steps = 2000000; a trial has at most 1000000 steps"));
  CHECK_FALSE(fs::exists(out));
  fs::remove(cfg);
}
#endif

#ifdef AEGSBFN_SWINGUP_EXE
TEST_CASE("aegsbfn-swingup: a trial length beyond the step limit is refused in its own terms",
          "[programs][run-folder]") {
  const fs::path out = freshDir("long"), cfg = freshDir("long.yaml");
  { std::ofstream(cfg) << "task:\n  trial_seconds: 1e12\n"; }
  const Result r =
      runProgram(AEGSBFN_SWINGUP_EXE, "--config " + cfg.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("task.trial_seconds = 1000000000000 s is 50000000000000 steps "
                                    "of agent.dt = 0.02 s; a trial has at most 1000000 steps "
                                    "(task.trial_seconds <= 20000 s at this agent.dt)"));
  CHECK_FALSE(fs::exists(out));
  fs::remove(cfg);
}
#endif

#if defined(AEGSBFN_MOUNTAINCAR_EXE) && defined(AEGSBFN_SWINGUP_EXE)
TEST_CASE(
    "aegsbfn-mountaincar, aegsbfn-swingup: resuming from every checkpoint gives the "
    "straight run's outputs",
    "[programs][run-folder]") {
  const fs::path mc = freshDir("mc.yaml"), su = freshDir("su.yaml");
  { std::ofstream(mc) << "task:\n  max_steps: 300\n"; }
  { std::ofstream(su) << "task:\n  trial_seconds: 4\n"; }
  checkResumeFromEveryCheckpoint(AEGSBFN_MOUNTAINCAR_EXE,
                                 "--seed 6 --eval 1 --config " + mc.string(), 3, "mountaincar");
  checkResumeFromEveryCheckpoint(AEGSBFN_SWINGUP_EXE, "--seed 6 --eval 1 --config " + su.string(),
                                 3, "swingup");
  fs::remove(mc);
  fs::remove(su);
}
#endif

#ifdef AEGSBFN_MAZE_EXE
TEST_CASE("aegsbfn-maze: the summary's failed-trial counters are the whole run's after a resume",
          "[programs][run-folder]") {
  checkResumeFromEveryCheckpoint(AEGSBFN_MAZE_EXE, "--seed 2 --eval 1", 4, "maze");
}
#endif

#ifdef AEGSBFN_MOUNTAINCAR_EXE
TEST_CASE("agent.dt must be the task's step in aegsbfn-pendulum and aegsbfn-mountaincar",
          "[programs][run-folder]") {
  const fs::path out = freshDir("dt"), cfg = freshDir("dt.yaml");
  { std::ofstream(cfg) << "agent:\n  dt: 0.01\n"; }
  Result r =
      runProgram(AEGSBFN_MOUNTAINCAR_EXE, "--config " + cfg.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("agent.dt = 0.010000 differs from the task's step, 1"));
#ifdef AEGSBFN_PENDULUM_EXE
  r = runProgram(AEGSBFN_PENDULUM_EXE, "--config " + cfg.string() + " --out " + out.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err,
             Catch::Contains("agent.dt = 0.010000 differs from the task's step, 0.050000 s"));
#endif
  CHECK_FALSE(fs::exists(out));
  fs::remove(cfg);
}
#endif

#ifdef AEGSBFN_STANDUP_EXE
TEST_CASE(
    "aegsbfn-standup: resuming from every checkpoint gives the straight run's summary.json "
    "(target_clamps too), monitor.csv, trials.csv and trajectories",
    "[programs][run-folder]") {
  const fs::path cfg = freshDir("short.yaml");
  { std::ofstream(cfg) << "task:\n  trial_seconds: 0.4\n  balance_seconds: 0.2\n"; }
  checkResumeFromEveryCheckpoint(AEGSBFN_STANDUP_EXE, "--seed 3 --eval 1 --config " + cfg.string(),
                                 3, "standup");
  const fs::path a = freshDir("standupId");
  REQUIRE(runProgram(AEGSBFN_STANDUP_EXE,
                     "--trials 1 --eval 0 --config " + cfg.string() + " --out " + a.string())
              .status == 0);
  CHECK_THAT(readText(a / "run-identity.txt"),
             Catch::Contains("model_file[0] = ") && Catch::Contains("hoap1.urdf, size ") &&
                 Catch::Contains("model_file[1] = ") && Catch::Contains("chair.urdf, size "));
  CHECK(summaryWithoutClock(a / "summary.json").count("target_clamps") == 1);
  // --eval-perturbed sets run.eval_perturbed: part of the identity, read by the
  // config's number parser
  CHECK_THAT(readText(a / "run-identity.txt"), Catch::Contains("run.eval_perturbed = 20\n"));
  const std::string ckpt = (a / "checkpoints" / checkpointName(1)).string();
  Result r = runProgram(AEGSBFN_STANDUP_EXE,
                        "--resume " + ckpt + " --out " + a.string() + " --eval-perturbed 3");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("run.eval_perturbed: this invocation has 3"));
  // the task's step and action bound are the agent's keys alone
  { std::ofstream(cfg) << "task:\n  dt: 0.02\n  u_max: 0.1\n"; }
  r = runProgram(AEGSBFN_STANDUP_EXE, "--config " + cfg.string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains(":2: task.dt: not a key: the control period is agent.dt") &&
                        Catch::Contains(":3: task.u_max: not a key: the largest target change "
                                        "per step is agent.u_max"));
  r = runProgram(AEGSBFN_STANDUP_EXE, "--eval-perturbed -1 --out " + freshDir("standupP").string());
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::Contains("--eval-perturbed (run.eval_perturbed): expected a whole "
                                    "number from 0 to 9223372036854775807, got '-1'"));
  fs::remove_all(a);
  fs::remove(cfg);
}
#endif

#ifdef AEGSBFN_STAMPING_EXE
TEST_CASE(
    "aegsbfn-stamping: resuming from every checkpoint gives the straight run's summary.json, "
    "monitor.csv and trials.csv, torn last lines included",
    "[programs][run-folder]") {
  checkResumeFromEveryCheckpoint(AEGSBFN_STAMPING_EXE, "--seed 2 --eval 1", 3, "stamping");
}
#endif
