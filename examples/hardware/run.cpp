// aegsbfn-run: runs a learned stand-up agent checkpoint (Kanoh & Itoh 2007,
// §4.1; the greedy actor of eq. 1) on joints through SafetyGuard and
// ControlLoop (docs/hardware.md, "Running a learned controller"):
//
//   aegsbfn-run --checkpoint RUN/checkpoints/checkpoint-best.aegc --target sim
//   aegsbfn-run --checkpoint C --target loopback --imu none
//   aegsbfn-run --checkpoint C --target dynamixel:/dev/ttyUSB0?baud=1000000 --imu none --realtime
//   aegsbfn-run --checkpoint C --target dynamixel:/dev/pts/N --imu dynamixel:200 [--faults SPEC]
//
// The agent is built as aegsbfn-standup builds it, from the run folder's
// config.yaml (--config, else the config.yaml next to the checkpoints
// folder). Targets: `sim`, the stand-up plant in-process (SagittalHumanoid,
// stepped once per period after the write; the trunk state from its chest
// IMU); `loopback` (LoopbackJoints placed at the seated start posture);
// `dynamixel:PATH` (DynamixelBus over a serial port; the joint map from
// --joint-map; the trunk pitch and rate from an IMU sub-controller on the
// same bus with --imu dynamixel:ID). Without an IMU the program refuses
// unless --imu none, which feeds an upright, still trunk (pitch 0, rate 0).
// --faults wraps the Dynamixel joints in FaultInjectingJoints and corrupts
// the policy's commands before the guard (run_options.hpp); --reset-after
// resumes from a latch.
// --realtime releases the periods on steady_clock; otherwise a clock that
// advances one period per period runs as fast as the target answers.
// Output: the guard's counters and the loop's statistics on stdout, and a
// CSV (--out) with one row per period: the state read, the policy's targets,
// the guard's output, the chest height (sim) and every guard counter.
// Exit status: 0, 1 run error, 2 usage, 3 the guard ended latched in safe-hold.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include "aegsbfn/hardware.hpp"
#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/fault_injecting_joints.hpp"
#include "aegsbfn/hardware/serial_port.hpp"
#include "aegsbfn/io/agent_checkpoint.hpp"
#include "common/cli_numbers.hpp"
#include "hardware/joint_map_yaml.hpp"
#include "hardware/run_options.hpp"
#include "hardware/run_program.hpp"

namespace {

namespace ex = aegsbfn::examples;
using aegsbfn::Index;

constexpr const char* program = "aegsbfn-run";
/// Periods of one run at most (about 28 h at 10 ms; the fault schedule and
/// the log grow with it).
constexpr std::int64_t kMaxPeriods = 10'000'000;

/// The stand-up plant as a JointHardware by reference (the plant cannot be
/// moved into the guard): forwards every call.
class PlantJoints {
 public:
  explicit PlantJoints(aegsbfn::SagittalHumanoid& plant) : plant_(&plant) {}
  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept {
    return plant_->jointNames();
  }
  aegsbfn::HardwareStatus configure() { return plant_->configure(); }
  aegsbfn::HardwareStatus activate() { return plant_->activate(); }
  aegsbfn::HardwareStatus deactivate() { return plant_->deactivate(); }
  aegsbfn::HardwareStatus read(aegsbfn::JointState& s) { return plant_->read(s); }
  aegsbfn::HardwareStatus write(const aegsbfn::JointCommand& c) { return plant_->write(c); }

 private:
  aegsbfn::SagittalHumanoid* plant_;
};
static_assert(aegsbfn::JointHardware<PlantJoints>);

struct Options {
  std::string checkpoint;
  std::optional<std::string> config;
  std::string target = "sim";
  std::optional<std::string> imu;
  std::optional<std::string> jointMap;
  std::optional<std::string> faults;
  std::int64_t resetAfter = 0;
  std::int64_t periods = -1;
  std::int64_t busTimeoutUs = 5000;
  bool realtime = false;
  std::string out = "run.csv";
  std::string limits = "task";
  std::optional<double> margin, maxVelocity, maxAcceleration, reflexVelocity;
};

/// The policy with the trunk read from an IMU sub-controller on the bus
/// first: a failed IMU read is a period without a command (the guard
/// repeats the last target, holds, and latches if it goes on), never a
/// state with a made-up trunk.
template <class Policy, class ReadImu>
class BusImuPolicy {
 public:
  BusImuPolicy(Policy& policy, ReadImu readImu, std::pair<double, double>& trunk, double& chest)
      : policy_(policy), readImu_(std::move(readImu)), trunk_(trunk), chest_(chest) {}
  bool operator()(const aegsbfn::JointState& s, aegsbfn::JointCommand& c) {
    aegsbfn::TrunkImuReading r;
    if (!readImu_(r)) {
      ++failures_;
      chest_ = std::nan("");
      return false;
    }
    trunk_ = {r.pitch, r.pitchRate};
    chest_ = r.chestHeight;
    return policy_(s, c);
  }
  [[nodiscard]] double lastPitch() const noexcept { return policy_.lastPitch(); }
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }

 private:
  Policy& policy_;
  ReadImu readImu_;
  std::pair<double, double>& trunk_;
  double& chest_;
  std::uint64_t failures_ = 0;
};

/// Runs the guarded loop and writes the CSV; returns the exit status.
template <class Hardware, class Clock, class Policy, class AfterWrite, class Chest>
int drive(aegsbfn::SafetyGuard<Hardware>& guard, Clock& clock, Policy& policy,
          AfterWrite&& afterWrite, Chest&& chest, std::int64_t periods, double dt,
          const std::string& csvPath, const std::string& targetName, std::int64_t resetAfter) {
  const std::vector<std::string>& names = guard.jointNames();
  std::ofstream csv(csvPath, std::ios::trunc);
  if (!csv) throw std::runtime_error("cannot write " + csvPath);
  csv.precision(17);
  csv << "period,t,mode";
  for (const char* p : {"q_", "dq_", "target_", "out_"})
    for (const auto& n : names) csv << ',' << p << n;
  csv << ",trunk_pitch,chest_height," << aegsbfn::SafetyCounters::csvHeader() << '\n';
  if (auto s = guard.configure(); !s) throw std::runtime_error("configure: " + s.detail);
  if (auto s = guard.activate(); !s) throw std::runtime_error("activate: " + s.detail);
  aegsbfn::ControlLoop<aegsbfn::SafetyGuard<Hardware>, Clock> loop(
      guard, clock,
      {.period = std::chrono::nanoseconds(std::llround(dt * 1e9)), .maxOverrunLevel = 3});
  double chestNow = 0.0;
  // The chest height after the policy: over a bus it comes with the IMU read.
  auto logged = [&](const aegsbfn::JointState& js, aegsbfn::JointCommand& c) {
    const bool has = policy(js, c);
    chestNow = chest();
    return has;
  };
  const auto wall0 = std::chrono::steady_clock::now();
  loop.start();
  std::int64_t latchedFor = 0, resets = 0;
  for (std::int64_t k = 0; k < periods; ++k) {
    loop.runPeriod(logged, afterWrite);
    latchedFor = guard.mode() == aegsbfn::GuardMode::SafeHold ? latchedFor + 1 : 0;
    if (resetAfter > 0 && latchedFor > 0 && latchedFor % resetAfter == 0) {  // until one succeeds
      loop.requestReset();
      ++resets;
    }
    const aegsbfn::JointState& js = loop.state();
    csv << k << ',' << js.timestamp << ',' << toString(guard.mode());
    for (Index i = 0; i < guard.size(); ++i) csv << ',' << js.positions[i];
    for (Index i = 0; i < guard.size(); ++i) csv << ',' << js.velocities[i];
    for (Index i = 0; i < guard.size(); ++i) csv << ',' << loop.command().positions[i];
    for (Index i = 0; i < guard.size(); ++i) csv << ',' << guard.lastOutput()[i];
    csv << ',' << policy.lastPitch() << ',';
    if (std::isfinite(chestNow)) csv << chestNow;
    csv << ',' << guard.counters().csvRow() << '\n';
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const aegsbfn::GuardMode endMode = guard.mode();
  (void)guard.deactivate();
  if (!csv) throw std::runtime_error("cannot write " + csvPath);

  const aegsbfn::SafetyCounters& c = guard.counters();
  const aegsbfn::LoopStats& st = loop.stats();
  std::cout << program << ": " << periods << " periods on " << targetName << " in " << wall
            << " s (" << double(periods) / wall << " periods/s); guard " << toString(endMode)
            << (endMode == aegsbfn::GuardMode::SafeHold
                    ? std::string(" (") + std::string(toString(guard.latchedFault())) + ")"
                    : std::string())
            << ", interventions " << c.interventions() << "\n";
  std::cout << "counters:";
  c.forEach([](std::string_view n, std::uint64_t v) { std::cout << ' ' << n << '=' << v; });
  std::cout << "\nloop: missed_periods=" << st.missedPeriods << " late_periods=" << st.latePeriods
            << " policy_exceptions=" << st.policyExceptions
            << " max_lateness_us=" << double(st.maxLateness.count()) / 1e3
            << " reset_requests=" << resets << "\n";
  for (std::size_t k = 0; k < guard.faultLog().size(); ++k) {
    const aegsbfn::FaultRecord& f = guard.faultLog()[k];
    std::cout << "fault: " << toString(f.fault) << " joint " << f.joint << " period " << f.period
              << " value " << f.value << "\n";
  }
  std::cout << "trajectory: " << csvPath << "\n";
  return endMode == aegsbfn::GuardMode::SafeHold ? 3 : 0;
}

template <class Hardware, class Policy, class AfterWrite, class Chest>
int driveWithClock(const Options& o, aegsbfn::SafetyGuard<Hardware>& guard, Policy& policy,
                   AfterWrite&& afterWrite, Chest&& chest, std::int64_t periods, double dt) {
  if (o.realtime) {
    aegsbfn::SteadyLoopClock clock;
    return drive(guard, clock, policy, afterWrite, chest, periods, dt, o.out, o.target,
                 o.resetAfter);
  }
  aegsbfn::FakeLoopClock clock;
  return drive(guard, clock, policy, afterWrite, chest, periods, dt, o.out, o.target, o.resetAfter);
}

/// The guard's parameters: limits from the URDF joints, the rate limits of
/// --limits (task: matched to the task, guard: the library's defaults).
aegsbfn::SafetyGuardParams guardParams(const Options& o, const ex::StandUpParams& task,
                                       const Eigen::Vector3d& jointLower,
                                       const Eigen::Vector3d& jointUpper,
                                       const Eigen::Vector3d& targetLower,
                                       const Eigen::Vector3d& targetUpper,
                                       const Eigen::VectorXd& measured,
                                       const Eigen::Vector3d& startTargets) {
  aegsbfn::SafetyGuardParams g;
  g.lower = jointLower;
  g.upper = jointUpper;
  g.period = task.dt;
  if (o.limits == "task") {
    ex::matchGuardToTask(g, task.uMax, task.dt, task.startTargetOffset,
                         (startTargets - measured).cwiseAbs().maxCoeff());
    const double room =
        std::min((targetLower - jointLower).minCoeff(), (jointUpper - targetUpper).minCoeff());
    g.positionMargin = std::clamp(room, 0.0, g.positionMargin);
  }
  if (o.margin) g.positionMargin = *o.margin;
  if (o.maxVelocity) g.maxVelocity = *o.maxVelocity;
  if (o.maxAcceleration) g.maxAcceleration = *o.maxAcceleration;
  if (o.reflexVelocity) g.reflexVelocity = *o.reflexVelocity;
  return g;
}

template <class Agent>
int runAgent(const Options& o, const ex::StandUpRunConfig& cfg, Agent& agent) {
  aegsbfn::io::loadAgentCheckpoint(o.checkpoint, agent);
  const ex::RunTarget target = ex::parseRunTarget(o.target);
  const ex::StandUpParams& task = cfg.task;
  const double trialPeriods = std::round(task.trialSeconds / task.dt);
  if (o.periods < 0 && !(trialPeriods <= double(kMaxPeriods)))
    throw ex::UsageError("task.trial_seconds / agent.dt = " + std::to_string(trialPeriods) +
                         " periods; a run has at most " + std::to_string(kMaxPeriods) +
                         " (pass --periods)");
  const std::int64_t periods = o.periods >= 0 ? o.periods : std::int64_t(trialPeriods);
  const std::vector<std::string> names{"hip_pitch", "knee", "ankle_pitch"};

  if (o.faults && target.kind != ex::RunTarget::Kind::Dynamixel)
    throw ex::UsageError("--faults: only with --target dynamixel:PATH");
  if (target.kind == ex::RunTarget::Kind::Sim) {
    if (o.imu && *o.imu != "plant")
      throw ex::UsageError(
          "--imu: the sim target reads the plant's chest IMU; expected "
          "'plant', got '" +
          *o.imu + "'");
    ex::StandUpTask standUp(task);  // the plant exactly as the training built it
    aegsbfn::SagittalHumanoid& plant = standUp.plant();
    const std::string imuFrame = plant.sagittalOptions().imuFrame;
    ex::StandUpGuardedPolicy<Agent> policy(agent, task, standUp.targetLower(),
                                           standUp.targetUpper(), [&plant, imuFrame] {
                                             const aegsbfn::ImuReading r = plant.imu(imuFrame);
                                             return std::pair{r.pitch, r.pitchRate};
                                           });
    aegsbfn::JointState first;
    if (auto s = plant.configure(); !s) throw std::runtime_error(s.detail);
    if (auto s = plant.read(first); !s) throw std::runtime_error(s.detail);
    aegsbfn::SafetyGuard<PlantJoints> guard(
        PlantJoints(plant),
        guardParams(o, task, plant.lowerLimits().head<3>(), plant.upperLimits().head<3>(),
                    standUp.targetLower(), standUp.targetUpper(), first.positions,
                    policy.startTargets()));
    std::string simFailure;
    auto step = [&] {
      if (auto s = plant.advance(); !s && simFailure.empty()) simFailure = s.detail;
    };
    auto chest = [&] { return plant.imu(imuFrame).position.z(); };
    const int rc = driveWithClock(o, guard, policy, step, chest, periods, task.dt);
    if (!simFailure.empty()) std::cout << "simulation failure: " << simFailure << "\n";
    return rc;
  }

  const ex::ImuSpec imu = ex::parseImuSpec(o.imu.value_or("plant"));
  const bool busImu = imu.kind == ex::ImuSpec::Kind::Dynamixel;
  if (busImu && target.kind != ex::RunTarget::Kind::Dynamixel)
    throw ex::UsageError("--imu " + *o.imu + ": an IMU on the bus needs --target dynamixel:PATH");
  if (imu.kind == ex::ImuSpec::Kind::Plant)
    throw ex::UsageError(
        "--target " + o.target +
        " has no IMU, but the stand-up agent observes the trunk pitch and its rate; pass --imu "
        "none to feed an upright, still trunk (pitch 0, rate 0; not the state the agent was "
        "trained on), --imu dynamixel:ID for an IMU sub-controller on the bus, or run --target "
        "sim");
  // The joint limits of the URDF, lumped as the plant lumps them; the target
  // range as the task narrows it.
  const aegsbfn::PlantBlueprint bp =
      aegsbfn::makeSagittalBlueprint(aegsbfn::readUrdf(task.robotUrdf));
  Eigen::Vector3d lower, upper;
  for (Index j = 0; j < 3; ++j) {
    lower[j] = bp.servos[std::size_t(j)].limits.lower;
    upper[j] = bp.servos[std::size_t(j)].limits.upper;
  }
  const Eigen::Vector3d tl =
      task.targetLower.empty() ? lower : Eigen::Vector3d(task.targetLower.data());
  const Eigen::Vector3d tu =
      task.targetUpper.empty() ? upper : Eigen::Vector3d(task.targetUpper.data());
  ex::StandUpGuardedPolicy<Agent> ranged(agent, task, tl, tu, [] { return std::pair{0.0, 0.0}; });
  auto nochest = [] { return std::nan(""); };

  if (target.kind == ex::RunTarget::Kind::Loopback) {
    aegsbfn::LoopbackJoints joints(names, task.dt, lower, upper);
    // The mock starts at the seated posture (start_angles).
    (void)joints.configure();
    (void)joints.activate();
    aegsbfn::JointCommand seat;
    seat.positions = Eigen::Vector3d(task.startAngles.data());
    if (auto s = joints.write(seat); !s) throw std::runtime_error("loopback: " + s.detail);
    joints.advance();
    (void)joints.deactivate();
    aegsbfn::JointState first;
    (void)joints.read(first);
    aegsbfn::SafetyGuard<aegsbfn::LoopbackJoints> guard(
        std::move(joints),
        guardParams(o, task, lower, upper, tl, tu, first.positions, ranged.startTargets()));
    auto step = [&] { guard.hardware().advance(); };
    return driveWithClock(o, guard, ranged, step, nochest, periods, task.dt);
  }

  aegsbfn::DynamixelBusParams bus;
  bus.joints = ex::readJointMap(o.jointMap.value_or(""), names);
  bus.timeout = std::chrono::microseconds(o.busTimeoutUs);
  aegsbfn::DynamixelBus<> dxl(aegsbfn::SerialPort(target.device, target.baud), bus);
  if (auto s = dxl.configure(); !s) throw std::runtime_error("dynamixel: " + s.detail);
  aegsbfn::JointState first;
  if (auto s = dxl.read(first); !s) throw std::runtime_error("dynamixel: " + s.detail);
  aegsbfn::TrunkImuReading trunk;
  if (busImu)
    if (auto s = aegsbfn::readTrunkImu(dxl, imu.id, trunk); !s)
      throw std::runtime_error("dynamixel: IMU: " + s.detail);
  const aegsbfn::SafetyGuardParams limits =
      guardParams(o, task, lower, upper, tl, tu, first.positions, ranged.startTargets());
  const ex::FaultSpec faults = o.faults ? ex::parseFaultSpec(*o.faults) : ex::FaultSpec{};

  // The guard owns the joints; the IMU is read through them, once per
  // period before the policy (after the joints' Sync Read, before the Sync
  // Write).
  auto run = [&](auto joints, auto&& busOf) -> int {
    using Joints = decltype(joints);
    aegsbfn::SafetyGuard<Joints> guard(std::move(joints), limits);
    double chestNow = std::nan("");
    std::pair<double, double> trunkNow{0.0, 0.0};
    ex::StandUpGuardedPolicy<Agent> policy(agent, task, tl, tu, [&] { return trunkNow; });
    auto readImu = [&](aegsbfn::TrunkImuReading& r) {
      if (!busImu) {  // --imu none: pitch 0, rate 0, no chest height
        r.chestHeight = std::nan("");
        return true;
      }
      return bool(aegsbfn::readTrunkImu(busOf(guard.hardware()), imu.id, r));
    };
    BusImuPolicy<ex::StandUpGuardedPolicy<Agent>, decltype(readImu)> withImu(policy, readImu,
                                                                             trunkNow, chestNow);
    auto chest = [&] { return chestNow; };
    ex::CommandFaults<decltype(withImu)> corrupted(withImu, faults.commandRate, faults.seed);
    const int rc = driveWithClock(
        o, guard, corrupted, [] {}, chest, periods, task.dt);
    const aegsbfn::DynamixelBusCounters& bc = busOf(guard.hardware()).counters();
    std::cout << "bus: requests=" << bc.requests << " retries=" << bc.retries
              << " timeouts=" << bc.timeouts << " crc_errors=" << bc.crcErrors
              << " imu_failures=" << withImu.failures() << "\n";
    if (o.faults) {
      std::cout << "injected: commands=" << corrupted.injected();
      if constexpr (!std::is_same_v<Joints, aegsbfn::DynamixelBus<>>) {
        const aegsbfn::InjectedCounts& n = guard.hardware().injected();
        for (std::size_t k = 1; k < n.byKind.size(); ++k)
          std::cout << ' ' << toString(static_cast<aegsbfn::InjectedFault>(k)) << '='
                    << n.byKind[k];
      }
      std::cout << "\n";
    }
    return rc;
  };
  if (o.faults && (faults.readRate > 0.0 || faults.writeRate > 0.0)) {
    aegsbfn::FaultScheduleParams schedule;
    schedule.seed = faults.seed;
    schedule.calls = static_cast<std::uint64_t>(periods) + 16;
    schedule.readFaultRate = faults.readRate;
    schedule.writeFaultRate = faults.writeRate;
    using Faulty = aegsbfn::FaultInjectingJoints<aegsbfn::DynamixelBus<>>;
    return run(Faulty(std::move(dxl), schedule),
               [](Faulty& f) -> aegsbfn::DynamixelBus<>& { return f.inner(); });
  }
  return run(std::move(dxl),
             [](aegsbfn::DynamixelBus<>& b) -> aegsbfn::DynamixelBus<>& { return b; });
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Options o;
    CLI::App app(
        "aegsbfn-run: runs a learned stand-up agent checkpoint on joints through the safety "
        "guard and the fixed-period control loop (docs/hardware.md).",
        program);
    app.add_option("--checkpoint", o.checkpoint, "agent checkpoint (.aegc) of aegsbfn-standup")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--config", o.config,
                   "the run's config.yaml (default: the config.yaml of the run folder holding "
                   "the checkpoint's checkpoints/ folder)")
        ->check(CLI::ExistingFile);
    app.add_option("--target", o.target,
                   "sim (the stand-up plant in-process), loopback, or "
                   "dynamixel:/dev/PATH[?baud=N] (default 1000000)");
    app.add_option("--imu", o.imu,
                   "trunk pitch source: plant (sim, the default there), dynamixel:ID (dynamixel: "
                   "the IMU sub-controller with that ID on the same bus, e.g. dynamixel:200) or "
                   "none (an upright, still trunk)");
    app.add_option("--faults", o.faults,
                   "dynamixel: inject faults, e.g. read=0.02,write=0.01,command=0.01,seed=3 "
                   "(readings and writes around the joints, commands before the guard)");
    ex::addWholeNumberOption(
        app, "--reset-after", o.resetAfter,
        "after a latch, request a reset this many periods later (0: stay latched)", 0);
    app.add_option("--joint-map", o.jointMap,
                   "dynamixel: YAML 'joints: [{name, id, direction, offset}]' in the order "
                   "hip_pitch, knee, ankle_pitch (default IDs 1, 2, 3, direction 1, offset 0)")
        ->check(CLI::ExistingFile);
    ex::addWholeNumberOption(
        app, "--bus-timeout-us", o.busTimeoutUs,
        "dynamixel: wait for each answer this long before a retry, us (default 5000)", 1,
        std::int64_t{3600} * 1000000);
    ex::addWholeNumberOption(app, "--periods", o.periods,
                             "control periods to run (default: task.trial_seconds / agent.dt)", 0,
                             kMaxPeriods);
    app.add_flag("--realtime", o.realtime,
                 "release periods on steady_clock (default: as fast as possible, a clock that "
                 "advances one period per period)");
    app.add_option("--out", o.out, "CSV of the periods (default run.csv)");
    app.add_option("--limits", o.limits,
                   "guard rate limits: task (let every command the task allows through: "
                   "docs/hardware.md) or guard (SafetyGuardParams defaults, 2 rad/s, 40 rad/s^2, "
                   "a 0.25 s start window and a 0.5 rad/s ramp)")
        ->check(CLI::IsMember({"task", "guard"}));
    ex::addRealNumberOption(app, "--margin", o.margin,
                            "guard position margin inside the URDF limits, rad",
                            ex::RealBound::NonNegative);
    ex::addRealNumberOption(app, "--max-velocity", o.maxVelocity, "guard velocity limit, rad/s",
                            ex::RealBound::Positive);
    ex::addRealNumberOption(app, "--max-acceleration", o.maxAcceleration,
                            "guard acceleration limit, rad/s^2", ex::RealBound::Positive);
    ex::addRealNumberOption(app, "--reflex-velocity", o.reflexVelocity,
                            "measured joint speed that counts towards the reflex, rad/s",
                            ex::RealBound::Positive);
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return app.exit(e) == 0 ? 0 : 2;
    }
    (void)ex::parseRunTarget(o.target);  // usage errors before any work
    if (o.imu) (void)ex::parseImuSpec(*o.imu);
    if (o.faults) (void)ex::parseFaultSpec(*o.faults);

    ex::StandUpRunConfig cfg;
    ex::ParameterTable table;
    cfg.declare(table);
    std::filesystem::path config;
    if (o.config) {
      config = *o.config;
    } else {
      config = std::filesystem::path(o.checkpoint).parent_path().parent_path() / "config.yaml";
      if (!std::filesystem::is_regular_file(config))
        throw ex::UsageError("no --config and no " + config.string() +
                             "; pass the run's config.yaml");
    }
    try {
      table.load(config.string());
    } catch (const std::runtime_error& e) {
      throw ex::UsageError(e.what());
    }
    cfg.resolve();
    const ex::StandUpRunConfig& c = cfg;
    if (c.run.growth == "ae") {
      auto a = ex::makeAgent<ex::StandUpRunConfig, aegsbfn::AeGsbfnGrowth, aegsbfn::AeGsbfnGrowth>(
          c, c.agent, c.run.seed);
      return runAgent(o, c, a);
    }
    if (c.run.growth == "a") {
      auto a = ex::makeAgent<ex::StandUpRunConfig, aegsbfn::AGsbfnGrowth, aegsbfn::AGsbfnGrowth>(
          c, c.agent, c.run.seed);
      return runAgent(o, c, a);
    }
    auto a = ex::makeAgent<ex::StandUpRunConfig, aegsbfn::NoGrowth, aegsbfn::NoGrowth>(c, c.agent,
                                                                                       c.run.seed);
    return runAgent(o, c, a);
  } catch (const ex::UsageError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}
