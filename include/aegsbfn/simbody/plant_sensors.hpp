// aegsbfn/simbody/plant_sensors.hpp - the sensors a plant reads from its
// multibody State: the trunk IMU (attitude and rates of a frame), contact
// flags per body, and the sole pressure sensors (four per foot, like
// HOAP-1's). No paper equation; the IMU gives the body roll and pitch of the
// tasks' states.
//
// Thread safety: plain values; a PressureSensorLayout is immutable after
// construction.
#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/config.hpp"
#include "aegsbfn/core/error.hpp"
#include "aegsbfn/simbody/penalty_contact_force.hpp"
#include "aegsbfn/simbody/plant_blueprint.hpp"

namespace aegsbfn {

/// Trunk attitude from the IMU frame.
struct ImuReading {
  double roll = 0.0;                                   ///< rad, about world x
  double pitch = 0.0;                                  ///< rad, about world y (forward lean > 0)
  double rollRate = 0.0;                               ///< rad/s, world x
  double pitchRate = 0.0;                              ///< rad/s, world y
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();      ///< rad/s, IMU frame
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< IMU origin in the world, m
};

/// The IMU reading of a frame. @param frame the frame's world pose;
/// @param omega the angular velocity of its body in the world, rad/s.
/// Roll and pitch are the tilt of the frame's z axis about world x and y.
[[nodiscard]] inline ImuReading imuReading(const Eigen::Isometry3d& frame,
                                           const Eigen::Vector3d& omega) {
  const Eigen::Vector3d z = frame.linear().col(2);
  ImuReading r;
  r.pitch = std::atan2(z.x(), z.z());
  r.roll = std::atan2(-z.y(), z.z());
  r.pitchRate = omega.y();
  r.rollRate = omega.x();
  r.gyro = frame.linear().transpose() * omega;
  r.position = frame.translation();
  return r;
}

/// What each body touches after a control step.
struct ContactFlags {
  std::vector<bool> floor;  ///< per blueprint body
  std::vector<bool> seat;   ///< per blueprint body
};

/// Sole pressure sensors: frames grouped four by four, one group per sole;
/// the four frames of a group lie on one body at the corners of a rectangle.
class PressureSensorLayout {
 public:
  PressureSensorLayout() = default;

  /// Throws std::invalid_argument naming a missing or misplaced frame.
  PressureSensorLayout(const PlantBlueprint& bp, const std::vector<std::string>& names) {
    constexpr const char* where = "PlantCore::setPressureSensors";
    if (names.size() % 4 != 0)
      throwInvalidArgument(where, "expected a multiple of 4 sensor frames, got ", names.size());
    for (std::size_t g = 0; g < names.size(); g += 4) {
      Foot fs;
      for (std::size_t k = 0; k < 4; ++k) {
        const BlueprintFrame* f = bp.findFrame(names[g + k]);
        if (f == nullptr) throwInvalidArgument("PlantCore", "no frame named '", names[g + k], "'");
        if (k == 0) fs.body = f->body;
        if (f->body != fs.body)
          throwInvalidArgument(where, "sensor frame '", names[g + k],
                               "' is not on the same body as '", names[g], "'");
        fs.xy.col(static_cast<Index>(k)) = f->pose.translation().head<2>();
      }
      fs.lo = fs.xy.rowwise().minCoeff();
      fs.hi = fs.xy.rowwise().maxCoeff();
      if (!((fs.hi - fs.lo).minCoeff() > 1e-6))
        throwInvalidArgument(where, "sensor frames '", names[g], "'.. do not span a rectangle");
      feet_.push_back(fs);
    }
    for (auto& fs : feet_)
      fs.share =
          1.0 / static_cast<double>(std::count_if(
                    feet_.begin(), feet_.end(), [&](const Foot& o) { return o.body == fs.body; }));
  }

  [[nodiscard]] Index sensors() const noexcept { return static_cast<Index>(4 * feet_.size()); }

  /// Vertical load at each sensor, N (in the order of the names). Each
  /// contact's vertical force on a sole body is split bilinearly over that
  /// sole's four sensors from where its contact point lies in the sensors'
  /// rectangle (clamped to it); this keeps the total and, inside the
  /// rectangle, the centre of pressure. Soles sharing a body (lumped legs)
  /// share its load equally. @param bodyPose (Index body) -> world pose;
  /// @param sphereBody (int sphere) -> the body of a contact sphere.
  template <class BodyPose, class SphereBody>
  void distribute(const std::vector<PenaltyContactForce::Contact>& contacts,
                  const BodyPose& bodyPose, const SphereBody& sphereBody,
                  Eigen::VectorXd& out) const {
    out.setZero(sensors());
    for (std::size_t g = 0; g < feet_.size(); ++g) {
      const Foot& fs = feet_[g];
      const Eigen::Isometry3d inv = bodyPose(fs.body).inverse();
      for (const auto& c : contacts) {
        if (sphereBody(c.sphere) != fs.body) continue;
        const Eigen::Vector2d p =
            (inv * Eigen::Vector3d(c.point[0], c.point[1], c.point[2])).head<2>();
        const Eigen::Vector2d a =
            ((p - fs.lo).cwiseQuotient(fs.hi - fs.lo)).cwiseMax(0.0).cwiseMin(1.0);
        for (Index k = 0; k < 4; ++k) {
          const bool hx = fs.xy(0, k) > 0.5 * (fs.lo.x() + fs.hi.x());
          const bool hy = fs.xy(1, k) > 0.5 * (fs.lo.y() + fs.hi.y());
          const double w = (hx ? a.x() : 1.0 - a.x()) * (hy ? a.y() : 1.0 - a.y());
          out[static_cast<Index>(4 * g) + k] += fs.share * w * c.force[2];
        }
      }
    }
  }

 private:
  struct Foot {
    Index body = -1;
    Eigen::Matrix<double, 2, 4> xy;  // sensor positions in the body frame
    Eigen::Vector2d lo, hi;
    double share = 1.0;
  };
  std::vector<Foot> feet_;
};

}  // namespace aegsbfn
