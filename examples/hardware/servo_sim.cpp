// aegsbfn-servo-sim - a chain of simulated Dynamixel X-series servos that
// answers ROBOTIS Protocol 2.0 on a pseudo-terminal (docs/hardware.md, "The
// simulated device"). It prints the terminal's path on the first line of
// stdout; a driver opens that path like a USB serial adapter, e.g.
//
//   aegsbfn-servo-sim --servos 20 &      # prints /dev/pts/N
//   DynamixelBus(SerialPort("/dev/pts/N", 1000000), params)
//
// Each servo is a first-order position servo (--plant none), or the servos
// are the three joints of the stand-up plant, built from a run's
// config.yaml exactly as aegsbfn-standup builds it, seated on the chair
// (--plant standup, with a trunk IMU sub-controller at --imu-id, 200 by
// default; StandUpChainModel). Time is real time, or with --lockstep one
// control period per Sync Write of goal positions (deterministic). Faults on
// request: corrupted CRCs, a silent servo, slow answers, a hardware-error
// status, and --exit-after (the device disappears). On exit it prints what
// it received: packets, goal writes, and goals outside --safe-ticks.
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "aegsbfn/hardware/simulated_dynamixel_chain.hpp"
#include "common/cli_numbers.hpp"
#if AEGSBFN_SERVO_SIM_STANDUP
#include "hardware/joint_map_yaml.hpp"
#include "hardware/run_program.hpp"
#include "hardware/standup_chain_model.hpp"
#endif

namespace {
volatile std::sig_atomic_t stopRequested = 0;
void onSignal(int) {
  stopRequested = 1;
}
}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "aegsbfn-servo-sim: simulated Dynamixel Protocol 2.0 servos on a pseudo-terminal. Prints "
      "the terminal's path, then answers until SIGINT/SIGTERM or --exit-after."};
  int servos = 2;
  std::vector<int> ids;
  std::string plant = "none";
  double timeConstant = 0.02;
  int corruptEvery = 0, silentId = -1, delayMicros = 0, alertId = -1, alertBits = 0x20;
  double exitAfter = 0.0;
  std::vector<int> safeTicks{0, 4095};
  std::optional<std::string> config, jointMap;
  std::optional<int> imuId;
  bool lockstep = false;
  double period = 0.01;
  namespace ex = aegsbfn::examples;
  ex::addWholeNumberOption(app, "--servos", servos,
                           "number of servos, IDs 1..N (ignored with --ids)", 1, 252);
  ex::addWholeNumberListOption(app, "--ids", ids, "explicit servo IDs, e.g. --ids 1 2 7", 0, 252);
  app.add_option("--plant", plant,
                 "servo model: 'none' (first-order servos) or 'standup' (the stand-up plant's "
                 "hip_pitch, knee, ankle_pitch as the servos of --joint-map, IDs 1 2 3 by default)")
      ->check(CLI::IsMember({"none", "standup"}));
  app.add_option("--config", config,
                 "standup: the run's config.yaml that builds the task (default: the defaults of "
                 "aegsbfn-standup)")
      ->check(CLI::ExistingFile);
  app.add_option("--joint-map", jointMap,
                 "standup: YAML 'joints: [{name, id, direction, offset}]' in the order hip_pitch, "
                 "knee, ankle_pitch (the file aegsbfn-run reads)")
      ->check(CLI::ExistingFile);
  ex::addWholeNumberOption(app, "--imu-id", imuId,
                           "ID of the trunk IMU sub-controller (standup: default 200; none: no "
                           "IMU unless given, and then it reads zeros)",
                           0, 252);
  app.add_flag("--lockstep", lockstep,
               "move on by one control period after each Sync Write of goal positions, never by "
               "real time (deterministic)");
  ex::addRealNumberOption(app, "--period", period,
                          "none: the control period of --lockstep, s (standup: agent.dt)",
                          ex::RealBound::Positive);
  ex::addRealNumberOption(app, "--time-constant", timeConstant,
                          "first-order servo time constant, s", ex::RealBound::Positive);
  ex::addWholeNumberOption(app, "--corrupt-every", corruptEvery,
                           "corrupt the CRC of every K-th answer (0: never)", 0);
  ex::addWholeNumberOption(app, "--silent-id", silentId, "this servo never answers", 0, 252);
  ex::addWholeNumberOption(app, "--delay-us", delayMicros,
                           "delay every answer by this many microseconds", 0, 10'000'000);
  ex::addWholeNumberOption(app, "--alert-id", alertId,
                           "this servo's answers carry the hardware-error alert bit", 0, 252);
  ex::addWholeNumberOption(app, "--alert-bits", alertBits,
                           "its Hardware Error Status (address 70): 1 voltage, 4 overheating, 8 "
                           "encoder, 16 electrical shock, 32 overload",
                           0, 255);
  ex::addRealNumberOption(
      app, "--exit-after", exitAfter,
      "close the terminal after this many seconds (the device disappears; 0: never)",
      ex::RealBound::NonNegative);
  ex::addWholeNumberListOption(app, "--safe-ticks", safeTicks,
                               "goal positions outside [MIN MAX] ticks are counted as unsafe", 0,
                               4095, 2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // a bad flag or number: a usage error
  }

  aegsbfn::dynamixel::SimulatedServoOptions options;
  options.timeConstant = timeConstant;
  options.safeMinTick = safeTicks[0];
  options.safeMaxTick = safeTicks[1];
  options.lockstepPeriod = lockstep ? period : 0.0;
  options.imuId = imuId.value_or(-1);
  aegsbfn::dynamixel::ServoChainModel* model = nullptr;
#if AEGSBFN_SERVO_SIM_STANDUP
  std::unique_ptr<ex::StandUpChainModel> standUp;
  if (plant == "standup") {
    ex::StandUpRunConfig cfg;
    ex::ParameterTable table;
    cfg.declare(table);
    if (config) table.load(*config);
    cfg.resolve();
    const std::vector<std::string> names{"hip_pitch", "knee", "ankle_pitch"};
    const auto map = ex::readJointMap(jointMap.value_or(""), names);
    ids.clear();
    for (const auto& j : map) ids.push_back(j.id);
    standUp = std::make_unique<ex::StandUpChainModel>(cfg.task, map);
    model = standUp.get();
    options.lockstepPeriod = lockstep ? cfg.task.dt : 0.0;
    options.imuId = imuId.value_or(aegsbfn::dynamixel::trunk_imu::defaultId);
  }
#else
  if (plant == "standup")
    throw std::runtime_error("--plant standup needs the Simbody bridge, which this build lacks");
#endif
  if (plant == "none" && (config || jointMap))
    throw std::runtime_error("--config and --joint-map belong to --plant standup");
  if (ids.empty())
    for (int i = 1; i <= servos; ++i) ids.push_back(i);
  aegsbfn::dynamixel::PtyDynamixelDevice device(ids, options, model);
  auto& f = device.faults();
  f.corruptEvery = corruptEvery;
  f.silentId = silentId;
  f.delayMicros = delayMicros;
  f.alertId = alertId;
  f.alertBits = alertBits;
  std::cout << device.path() << std::endl;

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const auto start = std::chrono::steady_clock::now();
  while (!stopRequested) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (exitAfter > 0.0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
            exitAfter)
      break;
  }
  device.stop();
  const auto& chain = device.chain();
  std::cerr << "aegsbfn-servo-sim: " << chain.packets() << " packets, " << chain.goalWrites()
            << " goal writes, " << chain.unsafeGoals() << " unsafe goals, " << device.bytesIn()
            << " bytes in, " << device.bytesOut() << " bytes out, " << chain.lockstepSteps()
            << " lockstep periods, " << chain.imuReads() << " IMU reads\n";
#if AEGSBFN_SERVO_SIM_STANDUP
  if (standUp)
    std::cerr << "aegsbfn-servo-sim: plant: " << standUp->steps()
              << " periods to t = " << standUp->time() << " s, " << standUp->goalClamps()
              << " goals clamped, " << standUp->droppedPeriods()
              << " periods dropped (behind real time)"
              << (standUp->failure().empty() ? std::string()
                                             : ", simulation failure: " + standUp->failure())
              << "\n";
#endif
  return 0;
} catch (const std::exception& e) {
  std::cerr << "aegsbfn-servo-sim: " << e.what() << '\n';
  return 1;
}
