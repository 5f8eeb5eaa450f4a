// aegsbfn/hardware/loopback_joints.hpp - LoopbackJoints, the minimal
// JointHardware model: commands are mirrored to the measured state. It is the
// mock for controller tests and the "copy this" example for a new driver
// (docs/concepts.md, "JointHardware"). No paper equation.
//
// Behaviour: write() validates the command (aegsbfn::validateJointCommand,
// including position limits if given) and stores it; advance() moves the clock
// by one step, copies the stored targets to positions, sets velocities to the
// commanded rates (or the finite difference over the step when no rates were
// given) and efforts to the feed-forward torques (or zero).
//
// Thread safety: one thread per object.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"
#include "aegsbfn/hardware/joint_lifecycle.hpp"

namespace aegsbfn {

class LoopbackJoints {
 public:
  /// @param names joint names (non-empty, unique)
  /// @param step  clock increment of advance(), s (> 0)
  /// @param lower,upper optional position limits, rad (empty: no limit check)
  explicit LoopbackJoints(std::vector<std::string> names, double step = 0.01,
                          Eigen::VectorXd lower = {}, Eigen::VectorXd upper = {})
      : names_(std::move(names)), lower_(std::move(lower)), upper_(std::move(upper)), step_(step) {
    ProblemList problems("LoopbackJoints");
    if (names_.empty()) problems.add("expected at least one joint name");
    for (std::size_t i = 0; i < names_.size(); ++i)
      for (std::size_t j = i + 1; j < names_.size(); ++j)
        if (names_[i] == names_[j]) problems.add("joint name '", names_[i], "' appears twice");
    problems.requirePositive("step", step_);
    const auto n = static_cast<Index>(names_.size());
    if (lower_.size() != upper_.size() || (lower_.size() != 0 && lower_.size() != n))
      problems.add("expected 0 or ", n, " lower/upper limits, got ", lower_.size(), "/",
                   upper_.size());
    problems.throwIfAny();
    state_.resize(n);
    target_.setZero(n);
  }

  [[nodiscard]] const std::vector<std::string>& jointNames() const noexcept { return names_; }

  HardwareStatus configure() { return lifecycle_.configure(); }
  HardwareStatus activate() { return lifecycle_.activate(); }
  HardwareStatus deactivate() { return lifecycle_.deactivate(); }

  HardwareStatus read(JointState& out) const {
    if (HardwareStatus s = lifecycle_.requireConfigured("read()"); !s) return s;
    out = state_;
    return {};
  }

  HardwareStatus write(const JointCommand& command) {
    if (HardwareStatus s = lifecycle_.requireActive("write()"); !s) return s;
    HardwareStatus s = validateJointCommand(command, size(), lower_, upper_);
    if (!s) return s;
    target_ = command.positions;
    rates_ = command.velocities;
    feedforward_ = command.feedforward;
    return s;
  }

  /// Completes one control period: the clock moves by step() and the stored
  /// command becomes the measured state.
  void advance() {
    if (rates_.size() == size())
      state_.velocities = rates_;
    else
      state_.velocities = (target_ - state_.positions) / step_;
    state_.positions = target_;
    if (feedforward_.size() == size())
      state_.efforts = feedforward_;
    else
      state_.efforts.setZero();
    state_.timestamp += step_;
    ++state_.sequence;
  }

  /// Sets the clock (e.g. to align with another device), s.
  void setTime(double t) noexcept { state_.timestamp = t; }
  void setStep(double step) {
    if (!(step > 0.0 && std::isfinite(step)))
      throwInvalidArgument("LoopbackJoints::setStep", "step must be finite and > 0, got ", step);
    step_ = step;
  }
  [[nodiscard]] double step() const noexcept { return step_; }
  [[nodiscard]] Index size() const noexcept { return static_cast<Index>(names_.size()); }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_;
  double step_;
  JointState state_;
  Eigen::VectorXd target_, rates_, feedforward_;
  JointLifecycle lifecycle_{"LoopbackJoints"};
};

static_assert(JointHardware<LoopbackJoints>, "LoopbackJoints must satisfy JointHardware");

}  // namespace aegsbfn
