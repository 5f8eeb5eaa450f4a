// examples/hardware/run_options.hpp - the parsed forms of aegsbfn-run's
// --imu and --faults (docs/hardware.md, "aegsbfn-run"), and CommandFaults,
// the seeded corruption of the policy's commands that --faults command=RATE
// puts between the learned controller and the safety guard.
//
//   --imu plant | none | dynamixel:ID       (ID in [0, 252], e.g. dynamixel:200)
//   --faults read=R,write=W,command=C,seed=N (each key optional; rates in [0, 1])
//
// read and write are FaultInjectingJoints' rates around the target's joints
// (NaN, stuck, dropped, delayed readings and velocity spikes; dropped and
// delayed writes); command is the probability per period that one joint's
// target becomes NaN, +1e300 or -1e300 (in turn).
//
// Thread safety: plain values; a CommandFaults is used by one thread.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "common/learning_program.hpp"
#include "common/number_parse.hpp"

namespace aegsbfn::examples {

/// Where the trunk pitch and rate come from.
struct ImuSpec {
  enum class Kind { Plant, None, Dynamixel };
  Kind kind = Kind::Plant;
  int id = -1;  ///< Dynamixel: the IMU sub-controller's ID
};

/// Parses "plant", "none" or "dynamixel:ID".
/// @throws UsageError naming what was expected and what came
[[nodiscard]] inline ImuSpec parseImuSpec(const std::string& text) {
  ImuSpec s;
  if (text == "plant") return s;
  if (text == "none") {
    s.kind = ImuSpec::Kind::None;
    return s;
  }
  const std::string prefix = "dynamixel:";
  if (text.rfind(prefix, 0) != 0)
    throw UsageError("--imu: expected plant, none or dynamixel:ID, got '" + text + "'");
  std::string why;
  const auto id = parseWholeNumber<std::int64_t>(text.substr(prefix.size()), 0, 252, why);
  if (!id) throw UsageError("--imu: dynamixel:ID: " + why);
  s.kind = ImuSpec::Kind::Dynamixel;
  s.id = static_cast<int>(*id);
  return s;
}

/// What --faults asks for.
struct FaultSpec {
  double readRate = 0.0;     ///< FaultInjectingJoints::readFaultRate
  double writeRate = 0.0;    ///< FaultInjectingJoints::writeFaultRate
  double commandRate = 0.0;  ///< CommandFaults' rate per period
  std::uint64_t seed = 1;
};

/// Parses "read=R,write=W,command=C,seed=N" (any subset, any order).
/// @throws UsageError naming the bad entry
[[nodiscard]] inline FaultSpec parseFaultSpec(const std::string& text) {
  FaultSpec f;
  if (text.empty()) throw UsageError("--faults: expected read=R,write=W,command=C,seed=N, got ''");
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string entry = text.substr(at, comma - at);
    const std::size_t eq = entry.find('=');
    if (eq == std::string::npos)
      throw UsageError("--faults: expected KEY=VALUE (keys read, write, command, seed), got '" +
                       entry + "'");
    const std::string key = entry.substr(0, eq), value = entry.substr(eq + 1);
    std::string why;
    if (key == "seed") {
      const auto seed =
          parseWholeNumber<std::int64_t>(value, 0, std::numeric_limits<std::int64_t>::max(), why);
      if (!seed) throw UsageError("--faults: seed: " + why);
      f.seed = static_cast<std::uint64_t>(*seed);
    } else if (key == "read" || key == "write" || key == "command") {
      std::size_t used = 0;
      double rate = -1.0;
      try {
        rate = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != value.size() || !(rate >= 0.0 && rate <= 1.0))
        throw UsageError("--faults: " + key + ": expected a rate in [0, 1], got '" + value + "'");
      (key == "read" ? f.readRate : key == "write" ? f.writeRate : f.commandRate) = rate;
    } else {
      throw UsageError("--faults: unknown key '" + key + "' (keys read, write, command, seed)");
    }
    at = comma + 1;
  }
  return f;
}

/// Corrupts a policy's commands on a seeded schedule (see the file comment).
template <class Policy>
class CommandFaults {
 public:
  CommandFaults(Policy& policy, double rate, std::uint64_t seed)
      : policy_(policy), rate_(rate), rng_(seed, 0x434d4446ULL) {}

  bool operator()(const JointState& s, JointCommand& c) {
    if (!policy_(s, c)) return false;
    if (rate_ > 0.0 && rng_.uniform() < rate_) {
      const auto j = static_cast<Index>(rng_.below(static_cast<std::uint64_t>(c.positions.size())));
      const double bad[3] = {std::numeric_limits<double>::quiet_NaN(), 1e300, -1e300};
      c.positions[j] = bad[injected_ % 3];
      ++injected_;
    }
    return true;
  }

  [[nodiscard]] double lastPitch() const noexcept { return policy_.lastPitch(); }
  /// Commands corrupted so far (NaN, +1e300, -1e300 in turn).
  [[nodiscard]] std::uint64_t injected() const noexcept { return injected_; }

 private:
  Policy& policy_;
  double rate_;
  RandomStream rng_;
  std::uint64_t injected_ = 0;
};

}  // namespace aegsbfn::examples
