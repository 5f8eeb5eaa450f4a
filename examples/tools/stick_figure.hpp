// stick_figure.hpp - StickFigure, the sagittal stick drawing of the robot
// from one trajectory row (joint angles, trunk pitch, base position), as in
// the paper's Fig. 7 (snapshots of the stand-up motion). No paper equation;
// planar forward kinematics of the lumped four-segment model of
// models/hoap1/README.md, "The sagittal lumped model".
//
// Assumptions (defaults are the HOAP-1 sagittal stand-up model, all in m and
// rad): x forward, z up; every pitch angle is a rotation about +y, so a
// segment with world pitch theta points "up" along (sin theta, cos theta):
// positive trunk pitch leans forward, hip pitch < 0 is flexion (thigh
// forward), knee > 0 is flexion (shank back), ankle pitch < 0 is
// dorsiflexion. World pitches chain: thigh = trunk + hip, shank = thigh +
// knee, foot = shank + ankle. Segment lengths: trunk 0.2435 (hip axis to
// head top), thigh 0.097, shank 0.100, ankle axis 0.040 above the sole,
// sole from 0.0375 behind to 0.0575 ahead of the ankle.
// Without a trunk-pitch column the foot is assumed flat (trunk pitch =
// -(hip + knee + ankle)); without base position columns the figure is
// placed with the ankle at x = 0 and the lowest sole point on z = 0.
// The base position, when present, is taken as the hip axis (the sagittal
// plant's trunk frame origin is the midpoint of the hip joints).
//
// Thread safety: pure functions.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "aegsbfn/core/error.hpp"
#include "trajectory.hpp"

namespace aegsbfn::tools {

struct StickFigure {
  struct Point {
    double x = 0.0;  ///< m, forward
    double z = 0.0;  ///< m, up
  };
  /// Column names (hip, knee, ankle pitch, rad) and geometry, see the file comment.
  struct Geometry {
    std::array<std::string, 3> joints{"hip_pitch", "knee", "ankle_pitch"};
    std::vector<std::string> trunkPitchColumns{"base_pitch", "trunk_pitch"};
    std::vector<std::string> baseXColumns{"base_x", "hip_x"};
    std::vector<std::string> baseZColumns{"base_z", "hip_z"};
    double trunk = 0.2435;
    double thigh = 0.097;
    double shank = 0.100;
    double ankleHeight = 0.040;
    double heel = 0.0375;
    double toe = 0.0575;

    void validate() const {
      ProblemList p("StickFigure::Geometry");
      p.requirePositive("trunk", trunk);
      p.requirePositive("thigh", thigh);
      p.requirePositive("shank", shank);
      p.requirePositive("ankleHeight", ankleHeight);
      p.requireFinite("heel", heel);
      p.requireFinite("toe", toe);
      for (const auto& j : joints)
        if (j.empty()) p.add("joint column names must not be empty");
      p.throwIfAny();
    }
  };

  /// Points toe, heel, ankle, knee, hip, head (one polyline).
  std::array<Point, 6> points;

  /// The figure for joint angles (rad) and trunk pitch (rad) with the hip at
  /// hip.
  [[nodiscard]] static StickFigure pose(const Geometry& g, double hipPitch, double knee,
                                        double anklePitch, double trunkPitch, Point hip) {
    const auto up = [](double th) { return Point{std::sin(th), std::cos(th)}; };
    const auto fwd = [](double th) { return Point{std::cos(th), -std::sin(th)}; };
    const double thighPitch = trunkPitch + hipPitch;
    const double shankPitch = thighPitch + knee;
    const double footPitch = shankPitch + anklePitch;
    StickFigure s;
    const Point head{hip.x + g.trunk * up(trunkPitch).x, hip.z + g.trunk * up(trunkPitch).z};
    const Point kneeP{hip.x - g.thigh * up(thighPitch).x, hip.z - g.thigh * up(thighPitch).z};
    const Point ankle{kneeP.x - g.shank * up(shankPitch).x, kneeP.z - g.shank * up(shankPitch).z};
    const Point u = up(footPitch), f = fwd(footPitch);
    const Point toe{ankle.x + g.toe * f.x - g.ankleHeight * u.x,
                    ankle.z + g.toe * f.z - g.ankleHeight * u.z};
    const Point heel{ankle.x - g.heel * f.x - g.ankleHeight * u.x,
                     ankle.z - g.heel * f.z - g.ankleHeight * u.z};
    s.points = {toe, heel, ankle, kneeP, hip, head};
    return s;
  }

  /// The figure of row `row` of a trajectory (see the file comment for the
  /// columns used and the fallbacks). Throws std::runtime_error naming the
  /// file when a joint column is missing.
  [[nodiscard]] static StickFigure fromRow(const Trajectory& t, std::size_t row,
                                           const Geometry& g) {
    g.validate();
    std::array<double, 3> q{};
    for (std::size_t k = 0; k < 3; ++k) q[k] = t.column(g.joints[k]).at(row);
    const auto pitchCol = t.resolveAny(g.trunkPitchColumns);
    const double pitch = pitchCol ? t.column(*pitchCol).at(row) : -(q[0] + q[1] + q[2]);
    const auto xCol = t.resolveAny(g.baseXColumns), zCol = t.resolveAny(g.baseZColumns);
    if (xCol && zCol)
      return pose(g, q[0], q[1], q[2], pitch, {t.column(*xCol).at(row), t.column(*zCol).at(row)});
    StickFigure s = pose(g, q[0], q[1], q[2], pitch, {0.0, 0.0});
    const double dx = -s.points[2].x;
    const double dz = -std::min(s.points[0].z, s.points[1].z);
    for (auto& p : s.points) p.x += dx, p.z += dz;
    return s;
  }
};

}  // namespace aegsbfn::tools
