// aegsbfn-run, the program (examples/hardware/run.cpp; docs/hardware.md,
// "Running a learned controller"): a stand-up checkpoint trained here by
// aegsbfn-standup, driven through SafetyGuard + ControlLoop on the plant
// in-process (the same joint trajectory, bit for bit, as aegsbfn-standup's
// own greedy replay of it, and zero interventions), on the loopback (the IMU
// refusal, then counted periods), and over a pseudo-terminal on
// aegsbfn-servo-sim (no failed read, no unsafe goal counted by the device).
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <csignal>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hardware/run_program.hpp"

#if !defined(AEGSBFN_RUN_EXE) || !defined(AEGSBFN_STANDUP_EXE) || !defined(AEGSBFN_SERVO_SIM)
#error "AEGSBFN_RUN_EXE, AEGSBFN_STANDUP_EXE and AEGSBFN_SERVO_SIM must name the programs"
#endif

namespace fs = std::filesystem;

extern char** environ;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("aegsbfn-test-run-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A CSV as a header and rows of cells.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    FAIL("no column " << name);
    return 0;
  }
  [[nodiscard]] double at(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

Csv readCsv(const fs::path& f) {
  Csv c;
  std::ifstream in(f);
  std::string line;
  for (bool first = true; std::getline(in, line); first = false) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (first)
      c.header = cells;
    else
      c.rows.push_back(cells);
  }
  return c;
}

/// Trains 3 short stand-up trials (1 s each) into dir; returns the checkpoint.
fs::path trainCheckpoint(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "short.yaml") << "task:\n  trial_seconds: 1\n  balance_seconds: 0.2\n";
  const fs::path out = dir / "train";
  REQUIRE(shell(std::string(AEGSBFN_STANDUP_EXE) +
                " --trials 3 --seed 7 --eval 0 --eval-perturbed 0 --config " +
                (dir / "short.yaml").string() + " --out " + out.string() + " >/dev/null 2>&1") ==
          0);
  const fs::path ckpt = out / "checkpoints" / "checkpoint-0000000003.aegc";
  REQUIRE(fs::exists(ckpt));
  return ckpt;
}

int runProgram(const std::string& args, const fs::path& log) {
  return shell(std::string(AEGSBFN_RUN_EXE) + " " + args + " >" + log.string() + " 2>&1");
}

}  // namespace

TEST_CASE(
    "aegsbfn-run: on the plant in-process a checkpoint repeats the stand-up replay bit "
    "for bit with zero interventions",
    "[hardware][program][simbody]") {
  const fs::path dir = freshDir("sim");
  const fs::path ckpt = trainCheckpoint(dir);
  // The direct reference: aegsbfn-standup's greedy replay steps StandUpTask.
  const int replay =
      shell(std::string(AEGSBFN_STANDUP_EXE) + " --replay " + ckpt.string() + " --config " +
            (dir / "train" / "config.yaml").string() + " --eval-perturbed 0 --out " +
            (dir / "replay").string() + " >/dev/null 2>&1");
  REQUIRE((replay == 0 || replay == 3));
  const Csv direct = readCsv(dir / "replay" / "replay.csv");
  REQUIRE(runProgram(
              "--checkpoint " + ckpt.string() + " --target sim --out " + (dir / "run.csv").string(),
              dir / "run.log") == 0);
  const Csv guarded = readCsv(dir / "run.csv");
  INFO(slurp(dir / "run.log"));
  REQUIRE(guarded.rows.size() == 100);  // trial_seconds / dt periods
  // Row k of both is the state at t = k dt (the replay stops at a fall).
  const std::size_t n = std::min(direct.rows.size(), guarded.rows.size());
  REQUIRE(n >= 20);
  double maxDiff = 0.0, moved = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    CHECK(guarded.at(k, "t") == direct.at(k, "t"));
    for (const char* j : {"hip_pitch", "knee", "ankle_pitch"}) {
      maxDiff = std::max(maxDiff, std::abs(guarded.at(k, std::string("q_") + j) - direct.at(k, j)));
      moved = std::max(moved, std::abs(direct.at(k, j) - direct.at(0, j)));
    }
  }
  CHECK(maxDiff == 0.0);  // the same doubles: the guard passed every command unchanged
  CHECK(moved > 0.01);    // and the controller did move the joints
  const std::size_t last = guarded.rows.size() - 1;
  CHECK(guarded.at(last, "periods") == 100);
  for (const char* c : {"position_clamps", "velocity_limits", "acceleration_limits", "ramp_limits",
                        "start_rejections", "reflex_trips", "held_commands", "safe_hold_latches",
                        "failed_writes", "stale_reads"})
    CHECK(guarded.at(last, c) == 0);
  CHECK(slurp(dir / "run.log").find("interventions 0") != std::string::npos);
  CHECK(guarded.at(0, "chest_height") > 0.2);

  // The library's default limits shape the same controller: a start window,
  // a ramp, and the trajectory leaves the replay's.
  REQUIRE(runProgram("--checkpoint " + ckpt.string() + " --target sim --limits guard --out " +
                         (dir / "guard.csv").string(),
                     dir / "guard.log") == 0);
  const Csv shaped = readCsv(dir / "guard.csv");
  CHECK(shaped.at(shaped.rows.size() - 1, "start_rejections") == 25);
  double shapedDiff = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    shapedDiff = std::max(shapedDiff, std::abs(shaped.at(k, "q_knee") - direct.at(k, "knee")));
  CHECK(shapedDiff > 1e-3);
  fs::remove_all(dir);
}

TEST_CASE(
    "aegsbfn-run: loopback without an IMU is refused, with --imu none it runs counted "
    "periods",
    "[hardware][program][simbody]") {
  const fs::path dir = freshDir("loopback");
  const fs::path ckpt = trainCheckpoint(dir);
  const std::string base = "--checkpoint " + ckpt.string() + " --target loopback";
  CHECK(runProgram(base, dir / "refused.log") == 2);
  CHECK(slurp(dir / "refused.log").find("has no IMU") != std::string::npos);
  REQUIRE(runProgram(base + " --imu none --periods 300 --out " + (dir / "loop.csv").string(),
                     dir / "loop.log") == 0);
  INFO(slurp(dir / "loop.log"));
  const Csv c = readCsv(dir / "loop.csv");
  REQUIRE(c.rows.size() == 300);
  const std::size_t last = 299;
  CHECK(c.at(last, "periods") == 300);
  CHECK(c.at(last, "failed_reads") == 0);
  CHECK(c.at(last, "stale_reads") == 0);
  CHECK(c.at(last, "safe_hold_latches") == 0);
  CHECK(c.at(last, "trunk_pitch") == 0.0);  // --imu none: an upright, still trunk
  CHECK(slurp(dir / "loop.log").find("interventions 0") != std::string::npos);
  for (std::size_t k = 1; k < c.rows.size(); ++k)  // the mock follows the guard's output
    CHECK(c.at(k, "q_knee") == c.at(k - 1, "out_knee"));
  fs::remove_all(dir);
}

TEST_CASE(
    "aegsbfn-run: over a pseudo-terminal on aegsbfn-servo-sim, no failed read and no unsafe "
    "goal",
    "[hardware][program][dynamixel][simbody]") {
  const fs::path dir = freshDir("dynamixel");
  const fs::path ckpt = trainCheckpoint(dir);
  // The joint map puts tick 2048 of every servo at the seated start posture
  // (the ankle servo mounted the other way round). A goal tick is 2048 +
  // direction (q - offset) 4096 / (2 pi); within the URDF limits of the three
  // joints the goals lie in [796, 4095] (the knee's lower limit 0 gives 796.4, rounded to 796),
  // so the device counts any goal below 796 as unsafe.
  std::ofstream(dir / "map.yaml")
      << "joints:\n"
         "  - {name: hip_pitch, id: 1, direction: 1, offset: -2.0}\n"
         "  - {name: knee, id: 2, direction: 1, offset: 1.9198621771937625}\n"
         "  - {name: ankle_pitch, id: 3, direction: -1, offset: -0.44}\n";
  int pipeFds[2];
  REQUIRE(::pipe(pipeFds) == 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
  std::vector<std::string> args{AEGSBFN_SERVO_SIM, "--servos", "3", "--safe-ticks", "796", "4095",
                                "--exit-after",    "120"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(::posix_spawn(&pid, AEGSBFN_SERVO_SIM, &actions, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipeFds[1]);
  FILE* child = ::fdopen(pipeFds[0], "r");
  REQUIRE(child != nullptr);
  char line[512] = {};
  REQUIRE(std::fgets(line, sizeof line, child) != nullptr);
  std::string path(line);
  while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
  REQUIRE(path.rfind("/dev/pts/", 0) == 0);
  const int rc = runProgram("--checkpoint " + ckpt.string() + " --target dynamixel:" + path +
                                "?baud=1000000 --imu none --bus-timeout-us 50000 --periods 300 "
                                "--realtime --joint-map " +
                                (dir / "map.yaml").string() +
                                " "
                                "--out " +
                                (dir / "dxl.csv").string(),
                            dir / "dxl.log");
  INFO(slurp(dir / "dxl.log"));
  CHECK(rc == 0);
  ::kill(pid, SIGTERM);  // the device prints its summary on exit
  std::string rest;
  while (std::fgets(line, sizeof line, child)) rest += line;
  std::fclose(child);
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFEXITED(status));
  const Csv c = readCsv(dir / "dxl.csv");
  REQUIRE(c.rows.size() == 300);
  CHECK(c.at(299, "periods") == 300);
  CHECK(c.at(299, "failed_reads") == 0);
  CHECK(c.at(299, "failed_writes") == 0);
  CHECK(c.at(299, "safe_hold_latches") == 0);
  // At the start posture the guard matched to the task lets every command through.
  CHECK(c.at(299, "start_rejections") == 0);
  CHECK(c.at(299, "ramp_limits") == 0);
  CHECK(c.at(299, "velocity_limits") == 0);
  CHECK(c.at(299, "position_clamps") == 0);
  CHECK(c.at(0, "q_knee") == Approx(1.9198621771937625).margin(2e-3));  // the map's offset
  INFO(rest);  // one Sync Write of 3 goals per period
  CHECK(rest.find(" 900 goal writes, 0 unsafe goals") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("aegsbfn-run: --target sim, loopback and dynamixel:PATH with a baud rate, bad ones named",
          "[hardware][program]") {
  using aegsbfn::examples::parseRunTarget;
  using aegsbfn::examples::RunTarget;
  using aegsbfn::examples::UsageError;
  CHECK(parseRunTarget("sim").kind == RunTarget::Kind::Sim);
  CHECK(parseRunTarget("loopback").kind == RunTarget::Kind::Loopback);
  const RunTarget d = parseRunTarget("dynamixel:/dev/ttyUSB0");
  CHECK(d.kind == RunTarget::Kind::Dynamixel);
  CHECK(d.device == "/dev/ttyUSB0");
  CHECK(d.baud == 1000000);
  CHECK(parseRunTarget("dynamixel:/dev/pts/3?baud=57600").baud == 57600);
  CHECK_THROWS_WITH(
      parseRunTarget("robot"),
      "--target: expected sim, loopback or dynamixel:/dev/PATH[?baud=N], got 'robot'");
  CHECK_THROWS_WITH(parseRunTarget("dynamixel:ttyUSB0"),
                    "--target: expected an absolute device path after 'dynamixel:', got 'ttyUSB0'");
  CHECK_THROWS_WITH(parseRunTarget("dynamixel:/dev/x?speed=1"),
                    "--target: expected '?baud=N' after the device path, got '?speed=1'");
  CHECK_THROWS_AS(parseRunTarget("dynamixel:/dev/x?baud=fast"), UsageError);
}
