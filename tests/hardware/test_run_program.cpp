// aegsbfn-run, the program (examples/hardware/run.cpp; docs/hardware.md,
// "Running a learned controller"): a stand-up checkpoint trained here by
// aegsbfn-standup, driven through SafetyGuard + ControlLoop on the plant
// in-process (the same joint trajectory, bit for bit, as aegsbfn-standup's
// own greedy replay of it, and zero interventions), on the loopback (the IMU
// refusal, then counted periods), and over a pseudo-terminal on
// aegsbfn-servo-sim (no failed read, no unsafe goal counted by the device),
// and on aegsbfn-servo-sim --plant standup --lockstep, where the same
// checkpoint over the bus, reading the trunk from the IMU sub-controller,
// follows its in-process run within the bus's quantisation with zero
// interventions, and with faults injected puts no unsafe goal on the device.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <csignal>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hardware/run_options.hpp"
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

/// aegsbfn-servo-sim as a child process: its terminal's path, then (finish)
/// its summary after SIGTERM.
class ServoSim {
 public:
  explicit ServoSim(const std::vector<std::string>& extra) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
    std::vector<std::string> args{AEGSBFN_SERVO_SIM};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    REQUIRE(::posix_spawn(&pid_, AEGSBFN_SERVO_SIM, &actions, nullptr, argv.data(), environ) == 0);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    out_ = ::fdopen(fds[0], "r");
    REQUIRE(out_ != nullptr);
    char line[512] = {};
    REQUIRE(std::fgets(line, sizeof line, out_) != nullptr);
    path_ = line;
    while (!path_.empty() && (path_.back() == '\n' || path_.back() == '\r')) path_.pop_back();
    REQUIRE(path_.rfind("/dev/pts/", 0) == 0);
  }
  ServoSim(const ServoSim&) = delete;
  ServoSim& operator=(const ServoSim&) = delete;
  ~ServoSim() {
    if (out_) (void)finish();
  }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// Stops the device and returns what it printed after the path.
  std::string finish() {
    ::kill(pid_, SIGTERM);
    std::string rest;
    char line[512] = {};
    while (std::fgets(line, sizeof line, out_)) rest += line;
    std::fclose(out_);
    out_ = nullptr;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    return rest;
  }

 private:
  pid_t pid_ = 0;
  FILE* out_ = nullptr;
  std::string path_;
};

/// The whole number printed right after `key` in `text` (-1 if absent).
long long numberAfter(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return -1;
  return std::stoll(text.substr(at + key.size()));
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
  // numbers are read by the config's parser: no wrap, no NaN, exit 2
  for (const auto& [args, message] :
       {std::pair<std::string, std::string>{"--periods 99999999999999999999",
                                            "--periods: expected a whole number from 0 to "
                                            "10000000, got '99999999999999999999'"},
        {"--periods -5", "--periods: expected a whole number from 0 to 10000000, got '-5'"},
        {"--margin nan", "--margin: expected a finite number"},
        {"--max-velocity 0", "--max-velocity: expected a finite number > 0, got '0'"},
        {"--bus-timeout-us 1e3",
         "--bus-timeout-us: expected a whole number from 1 to "
         "3600000000, got '1e3'"}}) {
    INFO(args);
    CHECK(runProgram(base + " --imu none " + args, dir / "number.log") == 2);
    CHECK_THAT(slurp(dir / "number.log"), Catch::Contains(message));
  }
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

TEST_CASE(
    "aegsbfn-run over dynamixel: on aegsbfn-servo-sim --plant standup --lockstep the "
    "checkpoint follows its in-process run within the bus quantisation, zero interventions",
    "[hardware][program][dynamixel][simbody]") {
  const fs::path dir = freshDir("standup-bus");
  const fs::path ckpt = trainCheckpoint(dir);
  const std::string config = (dir / "train" / "config.yaml").string();
  REQUIRE(runProgram(
              "--checkpoint " + ckpt.string() + " --target sim --out " + (dir / "sim.csv").string(),
              dir / "sim.log") == 0);
  ServoSim device({"--plant", "standup", "--lockstep", "--config", config, "--exit-after", "120"});
  // A long answer timeout: on a loaded machine a late answer must not be a
  // failed read, so the run is the same on any machine.
  const int rc = runProgram(
      "--checkpoint " + ckpt.string() + " --target dynamixel:" + device.path() +
          " --imu dynamixel:200 --bus-timeout-us 2000000 " + "--out " + (dir / "dxl.csv").string(),
      dir / "dxl.log");
  const std::string summary = device.finish();
  INFO(slurp(dir / "dxl.log"));
  INFO(summary);
  REQUIRE(rc == 0);
  const Csv sim = readCsv(dir / "sim.csv");
  const Csv bus = readCsv(dir / "dxl.csv");
  REQUIRE(sim.rows.size() == 100);
  REQUIRE(bus.rows.size() == 100);
  // One Sync Write per period, each one control period of the plant.
  CHECK(numberAfter(summary, "packets, ") == 300);  // "N goal writes"
  CHECK(summary.find(" 0 unsafe goals") != std::string::npos);
  CHECK(numberAfter(summary, "bytes out, ") == 100);  // "N lockstep periods"
  CHECK(numberAfter(summary, "plant: ") == 100);
  CHECK(summary.find("0 goals clamped") != std::string::npos);

  // Period 0 is the same seated state read through the bus: joint angles
  // within half a tick, the trunk within float32 rounding.
  const double halfTick = std::numbers::pi / 4096.0;
  for (const char* j : {"q_hip_pitch", "q_knee", "q_ankle_pitch"})
    CHECK(std::abs(bus.at(0, j) - sim.at(0, j)) <= halfTick + 1e-12);
  CHECK(std::abs(bus.at(0, "chest_height") - sim.at(0, "chest_height")) <= 1e-6);
  CHECK(std::abs(bus.at(0, "trunk_pitch") - sim.at(0, "trunk_pitch")) <= 1e-6);
  // The whole trace: within the documented tolerance (docs/hardware.md).
  double maxJoint = 0.0, maxChest = 0.0, chestMoved = 0.0;
  for (std::size_t k = 0; k < 100; ++k) {
    for (const char* j : {"q_hip_pitch", "q_knee", "q_ankle_pitch"})
      maxJoint = std::max(maxJoint, std::abs(bus.at(k, j) - sim.at(k, j)));
    maxChest = std::max(maxChest, std::abs(bus.at(k, "chest_height") - sim.at(k, "chest_height")));
    chestMoved =
        std::max(chestMoved, std::abs(sim.at(k, "chest_height") - sim.at(0, "chest_height")));
  }
  INFO("max joint difference " << maxJoint << " rad, max chest difference " << maxChest
                               << " m, chest moved " << chestMoved << " m");
  CHECK(chestMoved > 0.01);  // the controller did move the robot
  CHECK(maxJoint <= 0.01);
  CHECK(maxChest <= 0.005);
  CHECK(maxJoint > 0.0);  // the bus is not transparent: ticks
  const std::size_t last = 99;
  CHECK(bus.at(last, "periods") == 100);
  for (const char* c :
       {"position_clamps", "velocity_limits", "acceleration_limits", "ramp_limits",
        "start_rejections", "reflex_trips", "held_commands", "safe_hold_latches", "failed_reads",
        "failed_writes", "stale_reads", "non_finite_states", "non_finite_commands"})
    CHECK(bus.at(last, c) == 0);
  CHECK(slurp(dir / "dxl.log").find("interventions 0") != std::string::npos);
  CHECK(slurp(dir / "dxl.log").find("imu_failures=0") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE(
    "aegsbfn-run over dynamixel with faults injected: no unsafe goal reaches the stand-up "
    "device, counted by the device",
    "[hardware][program][dynamixel][simbody]") {
  const fs::path dir = freshDir("standup-faults");
  const fs::path ckpt = trainCheckpoint(dir);
  const std::string config = (dir / "train" / "config.yaml").string();
  ServoSim device({"--plant", "standup", "--lockstep", "--config", config, "--exit-after", "120"});
  const int rc =
      runProgram("--checkpoint " + ckpt.string() + " --target dynamixel:" + device.path() +
                     " --imu dynamixel:200 --bus-timeout-us 2000000 --periods 300 --reset-after 5 "
                     "--faults read=0.05,write=0.02,command=0.05,seed=3 --out " +
                     (dir / "faults.csv").string(),
                 dir / "faults.log");
  const std::string summary = device.finish();
  const std::string log = slurp(dir / "faults.log");
  INFO(log);
  INFO(summary);
  CHECK((rc == 0 || rc == 3));
  const Csv c = readCsv(dir / "faults.csv");
  REQUIRE(c.rows.size() == 300);
  const std::size_t last = 299;
  // Faults of every kind were injected and the guard saw them.
  CHECK(numberAfter(log, "injected: commands=") >= 5);
  for (const char* kind : {"non_finite_reading=", "dropped_read=", "dropped_write="})
    CHECK(numberAfter(log, kind) >= 1);
  CHECK(c.at(last, "non_finite_commands") >= 1);
  CHECK(c.at(last, "position_clamps") >= 1);  // the +-1e300 targets
  CHECK(c.at(last, "non_finite_states") >= 1);
  CHECK(c.at(last, "safe_hold_latches") >= 1);
  CHECK(c.at(last, "resets") >= 1);
  // And the device received goals, none of them unsafe (outside a joint's
  // limits by more than half a tick).
  CHECK(numberAfter(summary, "packets, ") >= 600);
  CHECK(summary.find(" 0 unsafe goals") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("aegsbfn-run: --imu and --faults are parsed, bad ones named", "[hardware][program]") {
  using aegsbfn::examples::ImuSpec;
  using aegsbfn::examples::parseFaultSpec;
  using aegsbfn::examples::parseImuSpec;
  CHECK(parseImuSpec("plant").kind == ImuSpec::Kind::Plant);
  CHECK(parseImuSpec("none").kind == ImuSpec::Kind::None);
  CHECK(parseImuSpec("dynamixel:200").id == 200);
  CHECK_THROWS_WITH(parseImuSpec("chest"),
                    "--imu: expected plant, none or dynamixel:ID, got 'chest'");
  CHECK_THROWS_AS(parseImuSpec("dynamixel:300"), aegsbfn::examples::UsageError);
  const auto f = parseFaultSpec("read=0.02,command=0.5,seed=9");
  CHECK(f.readRate == 0.02);
  CHECK(f.writeRate == 0.0);
  CHECK(f.commandRate == 0.5);
  CHECK(f.seed == 9);
  CHECK_THROWS_WITH(parseFaultSpec("read=2"), "--faults: read: expected a rate in [0, 1], got '2'");
  CHECK_THROWS_WITH(parseFaultSpec("spikes=0.1"),
                    "--faults: unknown key 'spikes' (keys read, write, command, seed)");
  CHECK_THROWS_WITH(parseFaultSpec("read"),
                    "--faults: expected KEY=VALUE (keys read, write, command, seed), got 'read'");
}
