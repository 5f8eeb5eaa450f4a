// examples/hardware/standup_chain_model.hpp - StandUpChainModel, the
// stand-up plant behind a simulated Dynamixel chain (aegsbfn-servo-sim
// --plant standup; docs/hardware.md, "The simulated device"). The plant is
// built exactly as the stand-up task builds it (StandUpTask: the HOAP-1
// sagittal model seated on the chair and settled), so that a controller
// driving it over the bus meets the state it was trained on.
//
// Servo i is joint i of the plant (hip_pitch, knee, ankle_pitch), mapped by
// the JointMapEntry as DynamixelBus maps it:
//   tick = zeroTick + direction (q - offset) / radiansPerTick,
// so the chain reports the plant's angles and rates in ticks and velocity
// units, and a goal tick becomes the servo target
//   q_target = direction (tick - zeroTick) radiansPerTick + offset,
// clamped to the joint's limits (as an X-series servo's Min/Max Position
// Limit clamp a goal; counted in goalClamps(); a goal more than half a tick
// outside is unsafe, counted by the chain). Time moves in whole control
// periods (task.dt): advance(dt) steps the plant once per full period
// accumulated (at most maxCatchUp at once; periods beyond are dropped and
// counted), writing the latest goals first. The trunk IMU fields are the
// plant's chest IMU: pitch, pitch rate and the chest height.
//
// Thread safety: one thread (the device's).
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/hardware/dynamixel_bus.hpp"
#include "aegsbfn/hardware/simulated_dynamixel_chain.hpp"
#include "standup/standup_task.hpp"

namespace aegsbfn::examples {

class StandUpChainModel final : public dynamixel::ServoChainModel {
 public:
  static constexpr int maxCatchUp = 10;

  /// @param task  the stand-up task's parameters (the run's config.yaml)
  /// @param map   one entry per plant joint, in the plant's order
  /// @param units tick and velocity units (DynamixelBusParams' defaults)
  /// @throws std::invalid_argument when the map does not have 3 entries
  StandUpChainModel(const StandUpParams& task, std::vector<JointMapEntry> map,
                    const DynamixelBusParams& units = {})
      : task_(task), plant_(task_.plant()), map_(std::move(map)), units_(units) {
    if (map_.size() != 3)
      throw std::invalid_argument("StandUpChainModel: expected 3 joints in the map, got " +
                                  std::to_string(map_.size()));
    imuFrame_ = plant_.sagittalOptions().imuFrame;
    lower_ = plant_.lowerLimits().head<3>();
    upper_ = plant_.upperLimits().head<3>();
    if (HardwareStatus s = plant_.configure(); !s) throw std::runtime_error(s.detail);
    if (HardwareStatus s = plant_.activate(); !s) throw std::runtime_error(s.detail);
    refresh();
    command_.positions.resize(3);
  }

  void setGoal(std::size_t servo, std::int32_t tick) override {
    if (servo >= 3) return;
    const JointMapEntry& j = map_[servo];
    double q = j.direction * (tick - units_.zeroTick) * units_.radiansPerTick + j.offset;
    if (q < lower_[Index(servo)] || q > upper_[Index(servo)]) {
      q = std::clamp(q, lower_[Index(servo)], upper_[Index(servo)]);
      ++goalClamps_;
    }
    if (!hasGoals_) command_.positions = state_.positions.head<3>();
    command_.positions[Index(servo)] = q;
    hasGoals_ = true;
    dirty_ = true;
  }

  /// Unsafe: outside the joint's limits by more than half a tick (the
  /// rounding of a goal on the limit).
  [[nodiscard]] bool unsafeGoal(std::size_t servo, std::int32_t tick) const override {
    if (servo >= 3) return false;
    const JointMapEntry& j = map_[servo];
    const double q = j.direction * (tick - units_.zeroTick) * units_.radiansPerTick + j.offset;
    const double half = 0.5 * units_.radiansPerTick;
    return q < lower_[Index(servo)] - half || q > upper_[Index(servo)] + half;
  }

  void advance(double dt) override {
    if (!(dt > 0.0)) return;
    const double period = task_.params().dt;
    pending_ += dt;
    int steps = 0;
    while (pending_ >= period * (1.0 - 1e-9)) {
      pending_ -= period;
      if (steps == maxCatchUp) {
        ++droppedPeriods_;
        continue;
      }
      step();
      ++steps;
    }
  }

  [[nodiscard]] double positionTicks(std::size_t servo) const override {
    const JointMapEntry& j = map_[servo];
    return units_.zeroTick +
           j.direction * (state_.positions[Index(servo)] - j.offset) / units_.radiansPerTick;
  }
  [[nodiscard]] double velocityTicksPerSecond(std::size_t servo) const override {
    return map_[servo].direction * state_.velocities[Index(servo)] / units_.radiansPerTick;
  }
  [[nodiscard]] dynamixel::TrunkImuFields trunk() const override {
    const ImuReading r = plant_.imu(imuFrame_);
    return {.pitchRate = r.pitchRate, .pitch = r.pitch, .chestHeight = r.position.z()};
  }
  [[nodiscard]] double time() const override { return state_.timestamp; }

  /// Control periods the plant has run.
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  /// Goals outside the joint limits, clamped.
  [[nodiscard]] std::uint64_t goalClamps() const noexcept { return goalClamps_; }
  /// Periods not run because the plant fell behind real time.
  [[nodiscard]] std::uint64_t droppedPeriods() const noexcept { return droppedPeriods_; }
  /// The first simulation failure (empty: none).
  [[nodiscard]] const std::string& failure() const noexcept { return failure_; }
  [[nodiscard]] const SagittalHumanoid& plant() const noexcept { return plant_; }

 private:
  void step() {
    if (dirty_) {
      if (HardwareStatus s = plant_.write(command_); !s && failure_.empty())
        failure_ = "write: " + s.detail;
      dirty_ = false;
    }
    if (HardwareStatus s = plant_.advance(); !s && failure_.empty()) failure_ = s.detail;
    ++steps_;
    refresh();
  }

  void refresh() {
    if (HardwareStatus s = plant_.read(state_); !s && failure_.empty())
      failure_ = "read: " + s.detail;
  }

  StandUpTask task_;
  SagittalHumanoid& plant_;
  std::vector<JointMapEntry> map_;
  DynamixelBusParams units_;
  std::string imuFrame_;
  Eigen::Vector3d lower_, upper_;
  JointState state_;
  JointCommand command_;
  bool hasGoals_ = false, dirty_ = false;
  double pending_ = 0.0;
  std::uint64_t steps_ = 0, goalClamps_ = 0, droppedPeriods_ = 0;
  std::string failure_;
};

}  // namespace aegsbfn::examples
