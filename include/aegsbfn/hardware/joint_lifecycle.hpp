// aegsbfn/hardware/joint_lifecycle.hpp - the configure/activate/deactivate
// state machine of the JointHardware protocol, shared by every device.
//
// A device owns one JointLifecycle, forwards configure(), activate() and
// deactivate() to it, and asks it before read() (must be configured) and
// write() (must be active). The refusals carry the device's name and the
// call, e.g. "plant: write() while not active", so every device reports the
// same mistakes in the same words.
//
// Thread safety: a plain value; the device's own rules apply.
#pragma once

#include <string>
#include <string_view>
#include <utility>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/hardware/joint_hardware.hpp"

namespace aegsbfn {

class JointLifecycle {
 public:
  /// @param device the name that starts every refusal message.
  explicit JointLifecycle(std::string device) : device_(std::move(device)) {}

  HardwareStatus configure() {
    configured_ = true;
    return {};
  }
  HardwareStatus activate() {
    if (!configured_)
      return HardwareStatus::failure(HardwareStatusCode::NotConfigured,
                                     concat(device_, ": activate() before configure()"));
    active_ = true;
    return {};
  }
  HardwareStatus deactivate() {
    active_ = false;
    return {};
  }

  /// Ok once configure() succeeded; else NotConfigured naming the call.
  [[nodiscard]] HardwareStatus requireConfigured(std::string_view call) const {
    if (configured_) return {};
    return HardwareStatus::failure(HardwareStatusCode::NotConfigured,
                                   concat(device_, ": ", call, " before configure()"));
  }
  /// Ok between activate() and deactivate(); else NotActive naming the call.
  [[nodiscard]] HardwareStatus requireActive(std::string_view call) const {
    if (active_) return {};
    return HardwareStatus::failure(HardwareStatusCode::NotActive,
                                   concat(device_, ": ", call, " while not active"));
  }

  [[nodiscard]] bool configured() const noexcept { return configured_; }
  [[nodiscard]] bool active() const noexcept { return active_; }

 private:
  std::string device_;
  bool configured_ = false;
  bool active_ = false;
};

}  // namespace aegsbfn
