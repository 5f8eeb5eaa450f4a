// aegsbfn/simbody/plant_visualizer.hpp - PlantVisualizer, the opt-in window
// on a running plant (Simbody's Visualizer). No paper equation.
//
// Headless runs never construct one (the Simbody libraries then need no
// display). Debian's library looks for "simbody-visualizer_d"; the
// constructor sets SIMBODY_VISUALIZER_NAME=simbody-visualizer unless the
// variable is already set. Any failure (no display, missing executable, the
// window closed or the child process died) is caught: the visualizer turns
// itself off, remembers why, and the simulation goes on.
//
// Thread safety: one thread per object.
#pragma once

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>

#include "aegsbfn/simbody/simbody.hpp"

namespace aegsbfn {

class PlantVisualizer {
 public:
  /// @param system the plant's system (outlives this object)
  /// @param frameRate frames per simulated second to draw, Hz (> 0)
  explicit PlantVisualizer(const SimTK::MultibodySystem& system, double frameRate = 30.0)
      : period_(frameRate > 0.0 ? 1.0 / frameRate : 1.0 / 30.0) {
    ::setenv("SIMBODY_VISUALIZER_NAME", "simbody-visualizer", /*overwrite=*/0);
    try {
      viz_ = std::make_unique<SimTK::Visualizer>(system);
      viz_->setSystemUpDirection(SimTK::ZAxis);
      viz_->setCameraClippingPlanes(0.01, 20.0);
      viz_->setGroundHeight(0.0);
      viz_->setMode(SimTK::Visualizer::Sampling);
      viz_->setDesiredFrameRate(frameRate);
      viz_->setBackgroundType(SimTK::Visualizer::GroundAndSky);
    } catch (const std::exception& e) {
      fail(e.what());
    } catch (...) {
      fail("unknown exception");
    }
  }

  /// Draws s if a frame is due (s.getTime() advanced by >= 1/frameRate).
  /// Never throws.
  void report(const SimTK::State& s) noexcept {
    if (!viz_ || (s.getTime() < last_ + period_ && s.getTime() >= last_)) return;
    last_ = s.getTime();
    try {
      viz_->report(s);
    } catch (const std::exception& e) {
      fail(e.what());
    } catch (...) {
      fail("unknown exception");
    }
  }

  [[nodiscard]] bool working() const noexcept { return viz_ != nullptr; }
  /// Why the visualizer stopped, or empty.
  [[nodiscard]] const std::string& failure() const noexcept { return failure_; }

 private:
  void fail(const char* why) noexcept {
    try {
      failure_ = why;
    } catch (...) {
    }
    viz_.reset();
  }

  std::unique_ptr<SimTK::Visualizer> viz_;
  std::string failure_;
  double period_;
  double last_ = -1e300;
};

}  // namespace aegsbfn
