// Hardware benchmarks: the overhead of SafetyGuard + ControlLoop per control
// period at 20 joints (against the bare LoopbackJoints read/write it wraps),
// and one Dynamixel Sync Write + Sync Read cycle of 20 servos against the
// simulated chain on a pseudo-terminal. A pseudo-terminal does not pace bytes
// at a baud rate, so the cycle also reports its byte count and the wire time
// those bytes take at 1 Mbaud (10 bits per byte). Results: docs/hardware.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "aegsbfn/hardware/control_loop.hpp"
#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"
#include "aegsbfn/hardware/safety_guard.hpp"
#include "aegsbfn/hardware/simulated_dynamixel_chain.hpp"

using namespace aegsbfn;

namespace {

std::vector<std::string> jointNames(int n) {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(std::string(1, 'j').append(std::to_string(i)));
  return names;
}

// A smooth target inside the limits, so the guard passes it unchanged.
void fillTarget(JointCommand& c, std::uint64_t k) {
  for (Index i = 0; i < c.positions.size(); ++i)
    c.positions[i] = 0.5 * std::sin(0.01 * double(k) + double(i));
}

void BM_LoopbackPeriod(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  LoopbackJoints joints(jointNames(n), 0.01);
  joints.configure();
  joints.activate();
  JointState s;
  JointCommand c;
  c.positions.setZero(n);
  std::uint64_t k = 0;
  for (auto _ : st) {
    joints.read(s);
    fillTarget(c, ++k);
    joints.write(c);
    joints.advance();
    benchmark::DoNotOptimize(s.positions.data());
  }
}
BENCHMARK(BM_LoopbackPeriod)->Arg(20);

void BM_GuardedPeriod(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  SafetyGuardParams p;
  p.lower = Eigen::VectorXd::Constant(n, -1.5);
  p.upper = Eigen::VectorXd::Constant(n, 1.5);
  p.startWindow = 0.0;
  p.rampVelocity = 1.0;
  SafetyGuard<LoopbackJoints> guard(LoopbackJoints(jointNames(n), 0.01), p);
  guard.configure();
  guard.activate();
  FakeLoopClock clock;
  ControlLoop loop(guard, clock);
  loop.start();
  std::uint64_t k = 0;
  auto policy = [&](const JointState&, JointCommand& c) {
    fillTarget(c, ++k);
    return true;
  };
  auto advance = [&] { guard.hardware().advance(); };
  for (int j = 0; j < 500; ++j) loop.runPeriod(policy, advance);
  if (guard.mode() != GuardMode::Running) st.SkipWithError("the guard did not reach Running");
  const auto before = guard.counters().interventions();
  for (auto _ : st) loop.runPeriod(policy, advance);
  st.counters["interventions"] = double(guard.counters().interventions() - before);
}
BENCHMARK(BM_GuardedPeriod)->Arg(20);

void BM_DynamixelSyncCycle(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  std::vector<int> ids;
  DynamixelBusParams p;
  for (int i = 0; i < n; ++i) {
    ids.push_back(i + 1);
    p.joints.push_back({std::string(1, 'j').append(std::to_string(i)), i + 1, 1, 0.0});
  }
  dynamixel::PtyDynamixelDevice device(ids);
  DynamixelBus bus(SerialPort(device.path(), 1000000), p);
  if (!bus.configure() || !bus.activate()) {
    st.SkipWithError("the simulated chain did not answer");
    return;
  }
  JointState s;
  JointCommand c;
  c.positions.setZero(n);
  std::uint64_t k = 0;
  const auto sent0 = bus.counters().bytesSent, received0 = bus.counters().bytesReceived;
  for (auto _ : st) {
    fillTarget(c, ++k);
    if (!bus.write(c) || !bus.read(s)) {
      st.SkipWithError("a cycle failed");
      return;
    }
  }
  const double cycles = double(st.iterations());
  const double bytes =
      double(bus.counters().bytesSent - sent0 + bus.counters().bytesReceived - received0) / cycles;
  st.counters["bytes_per_cycle"] = bytes;
  st.counters["wire_ms_at_1Mbaud"] = bytes * 10.0 / 1e6 * 1e3;
  st.counters["retries"] = double(bus.counters().retries);
}
BENCHMARK(BM_DynamixelSyncCycle)->Arg(20)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
