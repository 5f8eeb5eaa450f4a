// front_figure.hpp - FrontFigure, the front-view (y-z plane) stick drawing
// of the 3-D HOAP-1 from one row of its trajectory CSV, as in the paper's
// Fig. 13 (snapshots of the stamping motion). No paper equation; forward
// kinematics of the URDF joint chains (aegsbfn::SerialChain::fromModel).
//
// The model (models/hoap1/hoap1.urdf by default, read by aegsbfn::readUrdf)
// gives, for each side prefix ("r_", "l_"), the 6-joint chain from the
// pelvis link (base_link) to the sole link (<prefix>sole, on the sole plane
// under the ankle); the joint names of the chains name the CSV columns
// (r_hip_yaw, ..., l_ankle_roll, rad). The figure's points, in the world
// frame (x forward, y left, z up, m):
//  - per leg: the hip centre (the hip yaw joint's origin), the knee, the
//    ankle (the ankle pitch joint's origin), the sole point, and the sole's
//    two edges, the sole point +- the largest |y| of the foot link's
//    collision spheres along the foot's y axis (0.0325 m for HOAP-1);
//  - the trunk: the pelvis origin, the chest (the chest_imu link) and the
//    neck, the midpoint of the two shoulder joints (<prefix>shoulder_pitch),
//    with the shoulders themselves.
// The pelvis is placed by the base_x, base_y, base_z (m) and base_roll,
// base_pitch, base_yaw (rad, URDF roll-pitch-yaw) columns of the
// TrajectoryRecorder format. The drawing is the projection on the y-z plane
// seen from the front: the robot's left (+y) is on the viewer's right.
//
// Thread safety: immutable after construction.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "trajectory.hpp"

namespace aegsbfn::tools {

struct FrontFigure {
  /// A point of the front view, m: y lateral (left > 0), z up.
  struct Point {
    double y = 0.0;
    double z = 0.0;
  };
  /// Link and joint names of the model (see the file comment).
  struct Names {
    std::string pelvisLink = "base_link";
    std::array<std::string, 2> sides{"r_", "l_"};  ///< right, left
    std::string soleLink = "sole";                 ///< after the side prefix
    std::string chestLink = "chest_imu";
    std::string shoulderJoint = "shoulder_pitch";  ///< after the side prefix
  };
  /// One leg, proximal to distal.
  struct Leg {
    Point hip, knee, ankle, sole;
    Point soleRight, soleLeft;  ///< the sole's edges (-y and +y of the foot)
  };

  std::array<Leg, 2> legs;  ///< right, left
  Point pelvis, chest, neck;
  std::array<Point, 2> shoulders;  ///< right, left

  /// Right sole - ankle - knee - hip - left hip - knee - ankle - sole.
  [[nodiscard]] std::vector<Point> legLine() const {
    const Leg& r = legs[0];
    const Leg& l = legs[1];
    return {r.sole, r.ankle, r.knee, r.hip, l.hip, l.knee, l.ankle, l.sole};
  }
  /// Pelvis - chest - neck - right shoulder - left shoulder.
  [[nodiscard]] std::vector<Point> trunkLine() const {
    return {pelvis, chest, neck, shoulders[0], shoulders[1]};
  }
};

/// The forward kinematics behind FrontFigure, built once from a model.
class FrontKinematics {
 public:
  using Chain = SerialChain<6, double>;
  using LegAngles = Eigen::Matrix<double, 6, 1>;

  /// Throws std::invalid_argument naming the model and the missing link or
  /// joint when the model lacks one of names' parts.
  explicit FrontKinematics(const RobotModel& model, FrontFigure::Names names = {})
      : names_(std::move(names)), legs_{legChain(model, 0), legChain(model, 1)} {
    chest_ = originInPelvis(model, names_.chestLink);
    for (std::size_t s = 0; s < 2; ++s) {
      const std::string joint = names_.sides[s] + names_.shoulderJoint;
      const aegsbfn::Joint* j = model.findJoint(joint);
      if (j == nullptr)
        throwInvalidArgument("FrontKinematics", "model '", model.name, "' has no joint '", joint,
                             "'");
      shoulders_[s] = originInPelvis(model, j->child);
      soleHalfWidth_[s] = soleHalfWidth(model, names_.sides[s] + names_.soleLink);
    }
  }

  /// The leg chains, right and left; joint k of chain s names column k.
  [[nodiscard]] const std::array<Chain, 2>& legs() const noexcept { return legs_; }

  /// The figure for a pelvis pose in the world and the legs' angles (rad,
  /// chain order: hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll).
  [[nodiscard]] FrontFigure pose(const Eigen::Isometry3d& pelvis,
                                 const std::array<LegAngles, 2>& q) const {
    FrontFigure f;
    const auto at = [&](const Eigen::Vector3d& p) {
      const Eigen::Vector3d w = pelvis * p;
      return FrontFigure::Point{w.y(), w.z()};
    };
    for (std::size_t s = 0; s < 2; ++s) {
      auto ws = legs_[s].makeWorkspace();
      const Eigen::Isometry3d& sole = legs_[s].forwardKinematics(q[s], ws);
      const Eigen::Vector3d edge = soleHalfWidth_[s] * sole.linear().col(1);
      FrontFigure::Leg& leg = f.legs[s];
      leg.hip = at(ws.jointOrigins().col(0));
      leg.knee = at(ws.jointOrigins().col(3));
      leg.ankle = at(ws.jointOrigins().col(4));
      leg.sole = at(sole.translation());
      leg.soleRight = at(sole.translation() - edge);
      leg.soleLeft = at(sole.translation() + edge);
      f.shoulders[s] = at(shoulders_[s]);
    }
    f.pelvis = at(Eigen::Vector3d::Zero());
    f.chest = at(chest_);
    f.neck = at(0.5 * (shoulders_[0] + shoulders_[1]));
    return f;
  }

  /// The figure of row `row` of a trajectory. Throws std::runtime_error
  /// naming the file when a base or joint column is missing.
  [[nodiscard]] FrontFigure fromRow(const Trajectory& t, std::size_t row) const {
    Pose base;
    const char* xyz[3] = {"base_x", "base_y", "base_z"};
    const char* rpy[3] = {"base_roll", "base_pitch", "base_yaw"};
    for (int i = 0; i < 3; ++i) {
      base.xyz[i] = t.column(xyz[i]).at(row);
      base.rpy[i] = t.column(rpy[i]).at(row);
    }
    std::array<LegAngles, 2> q;
    for (std::size_t s = 0; s < 2; ++s)
      for (int k = 0; k < 6; ++k)
        q[s][k] = t.column(legs_[s].joints()[std::size_t(k)].name).at(row);
    return pose(base.transform(), q);
  }

 private:
  FrontFigure::Names names_;
  std::array<Chain, 2> legs_;
  Eigen::Vector3d chest_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 2> shoulders_{};
  std::array<double, 2> soleHalfWidth_{};

  [[nodiscard]] Chain legChain(const RobotModel& model, std::size_t side) const {
    return Chain::fromModel(model, names_.pelvisLink, names_.sides[side] + names_.soleLink);
  }

  /// The origin of `link` in the pelvis frame; only the last joint of the
  /// path may be revolute (its angle does not move its child's origin).
  [[nodiscard]] Eigen::Vector3d originInPelvis(const RobotModel& model,
                                               const std::string& link) const {
    if (model.findLink(link) == nullptr)
      throwInvalidArgument("FrontKinematics", "model '", model.name, "' has no link '", link, "'");
    const auto path = model.pathBetween(names_.pelvisLink, link);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (i + 1 < path.size() && path[i]->type != aegsbfn::Joint::Type::Fixed)
        throwInvalidArgument("FrontKinematics", "model '", model.name, "': link '", link,
                             "' moves with joint '", path[i]->name, "'");
      t = t * path[i]->origin.transform();
    }
    return t.translation();
  }

  /// The largest |y| of the collision spheres of the sole link's parent
  /// link (the foot), m.
  [[nodiscard]] static double soleHalfWidth(const RobotModel& model, const std::string& sole) {
    const aegsbfn::Joint* j = model.parentJoint(sole);
    const Link* foot = j ? model.findLink(j->parent) : nullptr;
    double w = 0.0;
    if (foot)
      for (const auto& c : foot->collisions) w = std::max(w, std::abs(c.origin.xyz.y()));
    return w;
  }
};

}  // namespace aegsbfn::tools
