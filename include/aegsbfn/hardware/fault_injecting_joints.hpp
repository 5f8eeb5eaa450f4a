// aegsbfn/hardware/fault_injecting_joints.hpp - FaultInjectingJoints<Hardware>,
// a JointHardware wrapper that corrupts readings and writes on a seeded
// schedule, for testing what sits above it (SafetyGuard, ControlLoop, a
// controller). No paper equation (docs/hardware.md, "Testing with faults").
//
// The schedule is drawn once, at construction, from a seed: one entry per
// read() call and one per write() call, for `calls` calls (later calls are
// clean). Faults are separated by at least `gap` clean calls, so each one is
// seen on its own by the layer above and can be accounted for exactly:
//  - NonFiniteReading: one joint's position becomes NaN, +Inf or -Inf;
//  - StuckReading: the last clean reading again (timestamp does not advance);
//  - DroppedRead: read() fails with Timeout;
//  - DelayedReading: the true reading of two read() calls ago;
//  - VelocitySpike: one joint's velocity reads +-spikeVelocity, in a run of
//    1..maxSpikeRun consecutive reads (the same joint);
//  - DroppedWrite: write() fails with Timeout and nothing reaches the joints;
//  - DelayedWrite: the joints get the previous command, this one next time.
// Drop bursts (maxStaleBurst dropped reads in a row) are drawn as well.
//
// Thread safety: one thread per object.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/core/random.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/loopback_joints.hpp"

namespace aegsbfn {

enum class InjectedFault : std::uint8_t {
  None,
  NonFiniteReading,
  StuckReading,
  DroppedRead,
  DelayedReading,
  VelocitySpike,
  DroppedWrite,
  DelayedWrite,
};

[[nodiscard]] constexpr std::string_view toString(InjectedFault f) noexcept {
  switch (f) {
    case InjectedFault::None:
      return "none";
    case InjectedFault::NonFiniteReading:
      return "non_finite_reading";
    case InjectedFault::StuckReading:
      return "stuck_reading";
    case InjectedFault::DroppedRead:
      return "dropped_read";
    case InjectedFault::DelayedReading:
      return "delayed_reading";
    case InjectedFault::VelocitySpike:
      return "velocity_spike";
    case InjectedFault::DroppedWrite:
      return "dropped_write";
    case InjectedFault::DelayedWrite:
      return "delayed_write";
  }
  return "unknown";
}

struct FaultScheduleParams {
  std::uint64_t seed = 1;
  std::uint64_t calls = 100000;  ///< scheduled read() and write() calls (each)
  double readFaultRate = 0.02;   ///< probability that a clean read starts a fault
  double writeFaultRate = 0.01;  ///< probability that a clean write starts a fault
  int gap = 2;                   ///< clean calls after every fault (>= 2)
  int maxSpikeRun = 5;           ///< longest run of velocity spikes
  double spikeVelocity = 50.0;   ///< rad/s
  int staleBurst = 3;            ///< length of a dropped-read burst
  double burstShare = 0.1;       ///< share of read faults that are bursts
};

/// Injected faults by kind (index = InjectedFault).
struct InjectedCounts {
  std::array<std::uint64_t, 8> byKind{};
  std::uint64_t nonFiniteCommands = 0;  ///< not injected here; for the caller's own tally

  [[nodiscard]] std::uint64_t operator[](InjectedFault f) const noexcept {
    return byKind[static_cast<std::size_t>(f)];
  }
};

template <JointHardware Hardware>
class FaultInjectingJoints {
 public:
  using HardwareType = Hardware;

  /// @param hardware the real (or simulated) joints, moved in
  /// @param params   the schedule; validated (gap >= 2, rates in [0, 1], ...)
  FaultInjectingJoints(Hardware hardware, FaultScheduleParams params)
      : hardware_(std::move(hardware)), params_(params) {
    ProblemList problems("FaultInjectingJoints");
    problems.requireInRange("readFaultRate", params_.readFaultRate, 0.0, 1.0);
    problems.requireInRange("writeFaultRate", params_.writeFaultRate, 0.0, 1.0);
    problems.requireInRange("burstShare", params_.burstShare, 0.0, 1.0);
    if (params_.gap < 2) problems.add("gap must be >= 2, got ", params_.gap);
    if (params_.maxSpikeRun < 1)
      problems.add("maxSpikeRun must be >= 1, got ", params_.maxSpikeRun);
    if (params_.staleBurst < 1) problems.add("staleBurst must be >= 1, got ", params_.staleBurst);
    problems.requirePositive("spikeVelocity", params_.spikeVelocity);
    problems.throwIfAny();
    n_ = static_cast<Index>(hardware_.jointNames().size());
    drawSchedule();
    for (auto& h : history_) h.resize(n_);
    clean_.resize(n_);
    pending_.positions.setZero(n_);
    lastCommand_.setZero(n_);
  }

  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept {
    return hardware_.jointNames();
  }
  HardwareStatus configure() { return hardware_.configure(); }
  HardwareStatus activate() { return hardware_.activate(); }
  HardwareStatus deactivate() { return hardware_.deactivate(); }

  HardwareStatus read(JointState& out) {
    const std::uint64_t k = reads_++;
    const Slot slot = k < readSchedule_.size() ? readSchedule_[k] : Slot{};
    JointState& truth = history_[k % history_.size()];
    if (HardwareStatus s = hardware_.read(truth); !s) return s;
    if (slot.fault != InjectedFault::None) ++counts_.byKind[static_cast<std::size_t>(slot.fault)];
    switch (slot.fault) {
      case InjectedFault::DroppedRead:
        return {HardwareStatusCode::Timeout, -1, {}};
      case InjectedFault::NonFiniteReading: {
        out = truth;
        const double bad[3] = {std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
        out.positions[slot.joint] = bad[k % 3];
        return {};
      }
      case InjectedFault::StuckReading:
        out = clean_;
        return {};
      case InjectedFault::DelayedReading:
        out = k >= 2 ? history_[(k - 2) % history_.size()] : truth;
        return {};
      case InjectedFault::VelocitySpike:
        out = truth;
        out.velocities[slot.joint] = slot.sign * params_.spikeVelocity;
        clean_ = out;
        return {};
      default:
        out = truth;
        clean_ = out;
        return {};
    }
  }

  HardwareStatus write(const JointCommand& command) {
    const std::uint64_t k = writes_++;
    lastCommand_ = command.positions;
    const InjectedFault f =
        k < writeSchedule_.size() ? writeSchedule_[k].fault : InjectedFault::None;
    if (f != InjectedFault::None) ++counts_.byKind[static_cast<std::size_t>(f)];
    if (f == InjectedFault::DroppedWrite) return {HardwareStatusCode::Timeout, -1, {}};
    if (f == InjectedFault::DelayedWrite && hasPending_) {
      HardwareStatus s = hardware_.write(pending_);
      pending_.positions = command.positions;
      return s;
    }
    HardwareStatus s = hardware_.write(command);
    if (s) {
      pending_.positions = command.positions;
      hasPending_ = true;
    }
    return s;
  }

  /// The fault scheduled for the next read() (None past the schedule).
  [[nodiscard]] InjectedFault nextReadFault() const noexcept {
    return reads_ < readSchedule_.size() ? readSchedule_[reads_].fault : InjectedFault::None;
  }
  /// The positions of the last command given to write() (before any fault), rad.
  [[nodiscard]] const Eigen::VectorXd& lastCommand() const noexcept { return lastCommand_; }
  /// Faults injected so far, by kind.
  [[nodiscard]] const InjectedCounts& injected() const noexcept { return counts_; }
  /// Velocity-spike runs injected so far: lengths, in order.
  [[nodiscard]] std::vector<int> spikeRunsSoFar() const {
    std::vector<int> runs;
    bool inRun = false;
    for (std::uint64_t k = 0; k < reads_ && k < readSchedule_.size(); ++k) {
      const bool spike = readSchedule_[k].fault == InjectedFault::VelocitySpike;
      if (spike && !inRun) runs.push_back(0);
      if (spike) ++runs.back();
      inRun = spike;
    }
    return runs;
  }
  /// Dropped-read bursts in the whole schedule.
  [[nodiscard]] std::uint64_t scheduledBursts() const noexcept { return bursts_; }
  [[nodiscard]] std::uint64_t reads() const noexcept { return reads_; }
  [[nodiscard]] std::uint64_t writes() const noexcept { return writes_; }
  [[nodiscard]] Hardware& inner() noexcept { return hardware_; }
  [[nodiscard]] const Hardware& inner() const noexcept { return hardware_; }

 private:
  struct Slot {
    InjectedFault fault = InjectedFault::None;
    Index joint = 0;
    double sign = 1.0;
  };

  void drawSchedule() {
    RandomStream rng(params_.seed, 0x4641554c54ULL);
    const auto calls = static_cast<std::size_t>(params_.calls);
    readSchedule_.assign(calls, Slot{});
    writeSchedule_.assign(calls, Slot{});
    const auto gap = static_cast<std::size_t>(params_.gap);
    for (std::size_t k = gap; k < calls;) {
      if (rng.uniform() >= params_.readFaultRate) {
        ++k;
        continue;
      }
      const Index joint = static_cast<Index>(rng.below(static_cast<std::uint64_t>(n_)));
      std::size_t length = 1;
      InjectedFault f;
      if (rng.uniform() < params_.burstShare) {
        f = InjectedFault::DroppedRead;
        length = static_cast<std::size_t>(params_.staleBurst);
        if (k + length <= calls) ++bursts_;
      } else {
        constexpr InjectedFault kinds[5] = {InjectedFault::NonFiniteReading,
                                            InjectedFault::StuckReading, InjectedFault::DroppedRead,
                                            InjectedFault::DelayedReading,
                                            InjectedFault::VelocitySpike};
        f = kinds[rng.below(5)];
        if (f == InjectedFault::VelocitySpike)
          length = 1 + static_cast<std::size_t>(
                           rng.below(static_cast<std::uint64_t>(params_.maxSpikeRun)));
      }
      const double sign = rng.uniform() < 0.5 ? -1.0 : 1.0;
      for (std::size_t j = 0; j < length && k < calls; ++j, ++k)
        readSchedule_[k] = {f, joint, sign};
      k += gap;
    }
    for (std::size_t k = gap; k < calls;) {
      if (rng.uniform() >= params_.writeFaultRate) {
        ++k;
        continue;
      }
      writeSchedule_[k].fault =
          rng.uniform() < 0.5 ? InjectedFault::DroppedWrite : InjectedFault::DelayedWrite;
      k += 1 + gap;
    }
  }

  Hardware hardware_;
  FaultScheduleParams params_;
  Index n_ = 0;
  std::vector<Slot> readSchedule_, writeSchedule_;
  std::array<JointState, 3> history_;
  JointState clean_;
  JointCommand pending_;
  Eigen::VectorXd lastCommand_;
  bool hasPending_ = false;
  std::uint64_t reads_ = 0, writes_ = 0, bursts_ = 0;
  InjectedCounts counts_;
};

static_assert(JointHardware<FaultInjectingJoints<LoopbackJoints>>,
              "FaultInjectingJoints must satisfy JointHardware");

}  // namespace aegsbfn
