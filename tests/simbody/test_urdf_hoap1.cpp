// Specification of models/hoap1/hoap1.urdf and chair.urdf, read through
// aegsbfn::readUrdf: the required totals (mass, standing height, hip
// height, 20 joints with their limits), an independent COM cross-check
// against the figure derived by hand, check_urdf, and the chair plus the seated start
// posture documented in models/hoap1/README.md.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>

#include "aegsbfn/simbody/urdf_reader.hpp"

namespace {

using aegsbfn::CollisionShape;
using aegsbfn::Joint;
using aegsbfn::RobotModel;

const std::string kModel = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf";
const std::string kChair = std::string(AEGSBFN_MODEL_DIR) + "/hoap1/chair.urdf";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// World poses of every link for the given joint angles (missing = 0), the
/// root placed at `base`. Brute force over the joint list, independent of
/// RobotModel::pathBetween.
std::map<std::string, Eigen::Isometry3d> linkPoses(
    const RobotModel& m, const std::map<std::string, double>& q,
    const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) {
  std::map<std::string, Eigen::Isometry3d> pose;
  for (const auto& l : m.links)
    if (m.parentJoint(l.name) == nullptr) pose[l.name] = base;
  bool grew = true;
  while (grew) {
    grew = false;
    for (const Joint& j : m.joints) {
      if (pose.count(j.child) || !pose.count(j.parent)) continue;
      Eigen::Isometry3d t = pose[j.parent] * j.origin.transform();
      const auto it = q.find(j.name);
      if (j.type == Joint::Type::Revolute && it != q.end())
        t.rotate(Eigen::AngleAxisd(it->second, j.axis));
      pose[j.child] = t;
      grew = true;
    }
  }
  return pose;
}

struct Sphere {
  std::string link, name;
  Eigen::Vector3d centre;
  double radius;
};

std::vector<Sphere> worldSpheres(const RobotModel& m,
                                 const std::map<std::string, Eigen::Isometry3d>& pose) {
  std::vector<Sphere> out;
  for (const auto& l : m.links)
    for (const auto& c : l.collisions)
      if (c.type == CollisionShape::Type::Sphere)
        out.push_back({l.name, c.name, pose.at(l.name) * c.origin.xyz, c.radius});
  return out;
}

const Sphere& sphereNamed(const std::vector<Sphere>& all, const std::string& name) {
  for (const auto& s : all)
    if (s.name == name) return s;
  FAIL("no collision sphere named " << name);
  return all.front();
}

double lowestSolePoint(const std::vector<Sphere>& spheres) {
  double z = std::numeric_limits<double>::infinity();
  for (const auto& s : spheres)
    if (s.name.find("_sole_") != std::string::npos) z = std::min(z, s.centre.z() - s.radius);
  return z;
}

}  // namespace

TEST_CASE("hoap1.urdf: total mass is inside 5.9-6.0 kg and is the S1 set scaled by 1.019",
          "[urdf][hoap1]") {
  const RobotModel m = aegsbfn::readUrdf(kModel);
  INFO("total mass " << m.totalMass());
  CHECK(m.totalMass() >= 5.9);
  CHECK(m.totalMass() <= 6.0);
  // Lumped S1 segment masses (models/hoap1/README.md) times the documented factor.
  const double f = 1.019;
  auto mass = [&](const char* link) { return m.findLink(link)->inertial->mass; };
  CHECK(mass("base_link") == Approx(2.3674 * f).epsilon(1e-4));
  for (const char* s : {"r_", "l_"}) {
    const std::string p = s;
    CHECK(mass((p + "hip_yaw_link").c_str()) + mass((p + "hip_roll_link").c_str()) +
              mass((p + "thigh_link").c_str()) ==
          Approx(0.717 * f).epsilon(1e-4));
    CHECK(mass((p + "shank_link").c_str()) == Approx(0.286 * f).epsilon(1e-4));
    CHECK(mass((p + "ankle_link").c_str()) + mass((p + "foot_link").c_str()) ==
          Approx(0.321 * f).epsilon(1e-4));
    CHECK(mass((p + "shoulder_pitch_link").c_str()) + mass((p + "shoulder_roll_link").c_str()) +
              mass((p + "upper_arm_link").c_str()) ==
          Approx(0.314 * f).epsilon(1e-4));
    CHECK(mass((p + "forearm_link").c_str()) == Approx(0.121 * f).epsilon(1e-4));
  }
}

TEST_CASE("hoap1.urdf: standing height 0.48 m and hip height 0.237 m in the zero pose",
          "[urdf][hoap1]") {
  const RobotModel m = aegsbfn::readUrdf(kModel);
  const auto pose = linkPoses(m, {});
  const auto spheres = worldSpheres(m, pose);
  const double floor = lowestSolePoint(spheres);
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& s : spheres) top = std::max(top, s.centre.z() + s.radius);
  INFO("floor " << floor << ", top " << top);
  CHECK(top - floor == Approx(0.48).margin(0.01));
  for (const char* hip : {"r_hip_pitch", "l_hip_pitch"}) {
    const Joint* j = m.findJoint(hip);
    REQUIRE(j != nullptr);
    const double z = (pose.at(j->parent) * j->origin.transform()).translation().z();
    CHECK(z - floor == Approx(0.237).margin(1e-9));
  }
  // Sole frames and the 8 pressure sensors lie in the sole plane.
  for (const char* s : {"r_sole", "l_sole", "r_fsr_1", "r_fsr_2", "r_fsr_3", "r_fsr_4", "l_fsr_1",
                        "l_fsr_2", "l_fsr_3", "l_fsr_4"}) {
    INFO(s);
    REQUIRE(pose.count(s) == 1);
    CHECK(pose.at(s).translation().z() == Approx(floor).margin(1e-12));
  }
  CHECK(pose.at("r_fsr_1").translation().x() - pose.at("r_sole").translation().x() ==
        Approx(0.045).margin(1e-12));
  CHECK(pose.at("l_fsr_4").translation().y() - pose.at("l_sole").translation().y() ==
        Approx(-0.0195).margin(1e-12));
}

TEST_CASE("hoap1.urdf: standing COM with arms hanging as derived by hand", "[urdf][hoap1]") {
  // Derived by hand from the S1 masses: (-0.009, 0, 0.248) m relative to the ankles/floor
  // independently (this model gives 0.2483 and -0.0091).
  const RobotModel m = aegsbfn::readUrdf(kModel);
  const auto pose =
      linkPoses(m, {{"r_shoulder_pitch", 90 * kDeg}, {"l_shoulder_pitch", 90 * kDeg}});
  const double floor = lowestSolePoint(worldSpheres(m, pose));
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (const auto& l : m.links)
    if (l.inertial) com += l.inertial->mass * (pose.at(l.name) * l.inertial->origin.xyz);
  com /= m.totalMass();
  const double ankleX = pose.at("r_ankle_link").translation().x();
  INFO("COM " << com.transpose() << ", floor " << floor);
  CHECK(com.z() - floor == Approx(0.248).margin(0.001));
  CHECK(com.x() - ankleX == Approx(-0.009).margin(0.001));
  CHECK(com.y() == Approx(0.0).margin(1e-12));
}

TEST_CASE("hoap1.urdf: exactly 20 revolute joints with the documented limits", "[urdf][hoap1]") {
  const RobotModel m = aegsbfn::readUrdf(kModel);
  struct Expected {
    const char* name;
    double lowerDeg, upperDeg, effort;
    Eigen::Vector3d axis;
  };
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  // models/hoap1/README.md, "Joint limits" (ranges, peak torque by motor type).
  const std::vector<Expected> expected = {
      {"r_hip_yaw", -90, 30, 3.0, Z},         {"r_hip_roll", -30, 20, 4.5, X},
      {"r_hip_pitch", -115, 70, 3.0, Y},      {"r_knee", 0, 120, 4.5, Y},
      {"r_ankle_pitch", -60, 60, 4.5, Y},     {"r_ankle_roll", -18, 18, 3.0, X},
      {"r_shoulder_pitch", -90, 150, 3.0, Y}, {"r_shoulder_roll", -95, 0, 3.0, Z},
      {"r_upper_arm_yaw", -90, 90, 3.0, X},   {"r_elbow", -90, 1, 3.0, Y},
      {"l_hip_yaw", -30, 90, 3.0, Z},         {"l_hip_roll", -20, 30, 4.5, X},
      {"l_hip_pitch", -115, 70, 3.0, Y},      {"l_knee", 0, 120, 4.5, Y},
      {"l_ankle_pitch", -60, 60, 4.5, Y},     {"l_ankle_roll", -18, 18, 3.0, X},
      {"l_shoulder_pitch", -90, 150, 3.0, Y}, {"l_shoulder_roll", 0, 95, 3.0, Z},
      {"l_upper_arm_yaw", -90, 90, 3.0, X},   {"l_elbow", -90, 1, 3.0, Y},
  };
  int revolute = 0;
  for (const auto& j : m.joints) revolute += j.type == Joint::Type::Revolute;
  CHECK(revolute == 20);
  for (const auto& e : expected) {
    INFO(e.name);
    const Joint* j = m.findJoint(e.name);
    REQUIRE(j != nullptr);
    CHECK(j->type == Joint::Type::Revolute);
    CHECK(j->limits.lower == Approx(e.lowerDeg * kDeg).margin(1e-6));
    CHECK(j->limits.upper == Approx(e.upperDeg * kDeg).margin(1e-6));
    CHECK(j->limits.effort == e.effort);
    CHECK(j->limits.velocity == 5.0);
    CHECK((j->axis - e.axis).norm() < 1e-12);
  }
  // With the arm hanging (shoulder pitch +90 deg), shoulder roll is a
  // rotation about the model x axis, i.e. abduction.
  const auto pose = linkPoses(m, {{"r_shoulder_pitch", 90 * kDeg}});
  const Joint* roll = m.findJoint("r_shoulder_roll");
  const Eigen::Vector3d rollAxis =
      (pose.at(roll->parent) * roll->origin.transform()).linear() * roll->axis;
  CHECK((rollAxis - X).norm() < 1e-9);
}

TEST_CASE("hoap1.urdf and chair.urdf pass check_urdf (liburdfdom-tools)", "[urdf][hoap1]") {
  if (std::system("command -v check_urdf > /dev/null 2>&1") != 0) {
    WARN("check_urdf not found (Debian package liburdfdom-tools); skipping");
    return;
  }
  for (const std::string& path : {kModel, kChair}) {
    INFO(path);
    CHECK(std::system(("check_urdf '" + path + "' > /dev/null 2>&1").c_str()) == 0);
  }
  // The tool does reject a broken file, so the checks above can fail.
  const std::string broken = std::string(AEGSBFN_TEST_DATA_DIR) + "/urdf/dangling_parent.urdf";
  CHECK(std::system(("check_urdf '" + broken + "' > /dev/null 2>&1").c_str()) != 0);
}

TEST_CASE("chair.urdf with the documented seated start: thighs on the seat, soles on the floor",
          "[urdf][hoap1][chair]") {
  const RobotModel chair = aegsbfn::readUrdf(kChair);
  REQUIRE(chair.links.size() == 1);
  REQUIRE(chair.links[0].collisions.size() == 1);
  const CollisionShape& seat = chair.links[0].collisions[0];
  REQUIRE(seat.type == CollisionShape::Type::Box);
  const double seatTop = seat.origin.xyz.z() + seat.size.z() / 2;
  const double front = seat.origin.xyz.x() + seat.size.x() / 2;
  const double back = seat.origin.xyz.x() - seat.size.x() / 2;
  const double halfWidth = seat.size.y() / 2;
  CHECK(seatTop == Approx(0.108).margin(1e-12));
  CHECK(front == Approx(0.0).margin(1e-12));
  CHECK(front - back >= 0.10);

  // The seated start posture of models/hoap1/README.md.
  const RobotModel m = aegsbfn::readUrdf(kModel);
  const std::map<std::string, double> q = {
      {"r_hip_pitch", -90 * kDeg},     {"l_hip_pitch", -90 * kDeg},
      {"r_knee", 110 * kDeg},          {"l_knee", 110 * kDeg},
      {"r_ankle_pitch", -20 * kDeg},   {"l_ankle_pitch", -20 * kDeg},
      {"r_shoulder_pitch", 90 * kDeg}, {"l_shoulder_pitch", 90 * kDeg}};
  for (const auto& [name, angle] : q) {
    const Joint* j = m.findJoint(name);
    CHECK(angle >= j->limits.lower);
    CHECK(angle <= j->limits.upper);
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(-0.087, 0.0, 0.134);
  const auto pose = linkPoses(m, q, base);
  const auto spheres = worldSpheres(m, pose);

  for (const char* name :
       {"r_sole_front_left", "r_sole_back_right", "l_sole_front_right", "l_sole_back_left"}) {
    INFO(name);
    const Sphere& s = sphereNamed(spheres, name);
    CHECK(s.centre.z() - s.radius == Approx(0.0).margin(1e-4));
  }
  for (const char* name : {"r_buttock", "r_thigh_back", "l_buttock", "l_thigh_back"}) {
    INFO(name);
    const Sphere& s = sphereNamed(spheres, name);
    CHECK(s.centre.z() - s.radius == Approx(seatTop).margin(1e-4));
    CHECK(s.centre.x() < front);
    CHECK(s.centre.x() > back);
    CHECK(std::abs(s.centre.y()) < halfWidth);
  }
  // The buttocks carry the seated weight under the hip axes (not ahead of
  // them): with the trunk's COM behind the hips, spheres ahead of the axis
  // let the seated robot rock back onto its pelvis (models/hoap1/README.md).
  const Joint* hip = m.findJoint("r_hip_pitch");
  const double hipX = (pose.at(hip->parent) * hip->origin.transform()).translation().x();
  for (const char* name : {"r_buttock", "l_buttock"}) {
    INFO(name);
    CHECK(std::abs(sphereNamed(spheres, name).centre.x() - hipX) < 1e-3);
  }
  // Knee axes 0.010 m ahead of the front edge.
  const Joint* knee = m.findJoint("r_knee");
  CHECK((pose.at(knee->parent) * knee->origin.transform()).translation().x() - front ==
        Approx(0.010).margin(1e-9));
  // Nothing else touches the seat slab (distance from each sphere centre to
  // the box exceeds its radius).
  for (const auto& s : spheres) {
    if (s.name.find("buttock") != std::string::npos ||
        s.name.find("thigh_back") != std::string::npos)
      continue;
    const Eigen::Vector3d lo(back, -halfWidth, seatTop - seat.size.z());
    const Eigen::Vector3d hi(front, halfWidth, seatTop);
    const Eigen::Vector3d nearest = s.centre.cwiseMax(lo).cwiseMin(hi);
    INFO(s.name << " at " << s.centre.transpose());
    CHECK((s.centre - nearest).norm() > s.radius);
  }
}
