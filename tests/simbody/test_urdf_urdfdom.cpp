// aegsbfn::parseUrdf against urdfdom (liburdfdom-dev, the URDF parser of ROS),
// an independent reading of the same files. Built only when urdfdom is found.
//
// Two specifications:
//  * oracle: on every valid URDF of the project (hoap1.urdf, chair.urdf and the
//    fuzz seed that uses every XML construct the reader accepts) the two
//    parsers give the same robot: links, inertials, collision shapes, joints,
//    origins, axes (urdfdom's normalised here; it keeps them as written) and
//    limits, exactly (both read the same decimal text into doubles);
//  * why the reader is not built on urdfdom (docs/model.md, "Why not
//    urdfdom"): Debian 12's urdfdom 3.0.1 accepts most of the damaged
//    fixtures in tests/data/urdf/, all of which parseUrdf refuses. If a newer
//    urdfdom refuses them too, this test fails and the choice is due again.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "aegsbfn/simbody/urdf_reader.hpp"

namespace {

using aegsbfn::CollisionShape;
using aegsbfn::Joint;
using aegsbfn::RobotModel;

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// urdfdom's model of the text, null if urdfdom refuses it. Its messages go
/// through console_bridge's process-wide handler; the test silences them.
urdf::ModelInterfaceSharedPtr urdfdomModel(const std::string& text) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return urdf::parseURDF(text);
}

Eigen::Vector3d vec(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

Eigen::Matrix3d rotation(const urdf::Rotation& r) {
  return Eigen::Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix();
}

void checkPose(const aegsbfn::Pose& ours, const urdf::Pose& theirs) {
  CHECK(ours.xyz == vec(theirs.position));
  CHECK((ours.rotation() - rotation(theirs.rotation)).norm() < 1e-12);
}

void checkSameRobot(const RobotModel& ours, const urdf::ModelInterface& theirs) {
  CHECK(ours.name == theirs.getName());
  REQUIRE(ours.links.size() == theirs.links_.size());
  REQUIRE(ours.joints.size() == theirs.joints_.size());
  for (const aegsbfn::Link& link : ours.links) {
    INFO("link " << link.name);
    const urdf::LinkConstSharedPtr other = theirs.getLink(link.name);
    REQUIRE(other);
    REQUIRE(bool(link.inertial) == bool(other->inertial));
    if (link.inertial) {
      const urdf::Inertial& in = *other->inertial;
      CHECK(link.inertial->mass == in.mass);
      Eigen::Matrix3d inertia;
      inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      CHECK(link.inertial->inertia == inertia);
      checkPose(link.inertial->origin, in.origin);
    }
    REQUIRE(link.collisions.size() == other->collision_array.size());
    for (std::size_t k = 0; k < link.collisions.size(); ++k) {
      INFO("collision #" << k + 1);
      const CollisionShape& shape = link.collisions[k];
      const urdf::Collision& col = *other->collision_array[k];
      CHECK(shape.name == col.name);
      checkPose(shape.origin, col.origin);
      REQUIRE(col.geometry);
      if (shape.type == CollisionShape::Type::Sphere) {
        REQUIRE(col.geometry->type == urdf::Geometry::SPHERE);
        CHECK(shape.radius == static_cast<const urdf::Sphere&>(*col.geometry).radius);
      } else {
        REQUIRE(col.geometry->type == urdf::Geometry::BOX);
        CHECK(shape.size == vec(static_cast<const urdf::Box&>(*col.geometry).dim));
      }
    }
  }
  for (const Joint& joint : ours.joints) {
    INFO("joint " << joint.name);
    const urdf::JointConstSharedPtr other = theirs.getJoint(joint.name);
    REQUIRE(other);
    CHECK(joint.parent == other->parent_link_name);
    CHECK(joint.child == other->child_link_name);
    checkPose(joint.origin, other->parent_to_joint_origin_transform);
    if (joint.type == Joint::Type::Fixed) {
      CHECK(other->type == urdf::Joint::FIXED);
      continue;
    }
    REQUIRE(other->type == urdf::Joint::REVOLUTE);
    CHECK((joint.axis - vec(other->axis).normalized()).norm() < 1e-15);
    REQUIRE(other->limits);
    CHECK(joint.limits.lower == other->limits->lower);
    CHECK(joint.limits.upper == other->limits->upper);
    CHECK(joint.limits.effort == other->limits->effort);
    CHECK(joint.limits.velocity == other->limits->velocity);
  }
  // The same root: the one link that is nobody's child.
  REQUIRE(theirs.getRoot());
  CHECK(ours.parentJoint(theirs.getRoot()->name) == nullptr);
}

}  // namespace

TEST_CASE("parseUrdf and urdfdom read the same robot from every valid URDF of the project",
          "[urdf][urdfdom]") {
  for (const std::string& path :
       {std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf",
        std::string(AEGSBFN_MODEL_DIR) + "/hoap1/chair.urdf",
        std::string(AEGSBFN_TEST_DATA_DIR) + "/../fuzz/corpus/urdf/xml-constructs.urdf"}) {
    INFO(path);
    const std::string text = readAll(path);
    const RobotModel ours = aegsbfn::parseUrdf(text, path);
    const urdf::ModelInterfaceSharedPtr theirs = urdfdomModel(text);
    REQUIRE(theirs);
    checkSameRobot(ours, *theirs);
  }
}

TEST_CASE("urdfdom accepts five of the damaged fixtures that parseUrdf refuses",
          "[urdf][urdfdom]") {
  // cycle.urdf is left out: urdfdom accepts it too, but its links then hold
  // each other through shared pointers and leak (LeakSanitizer in the
  // sanitizer build); `check_urdf tests/data/urdf/cycle.urdf` shows it
  // accepted, with 'shin' and 'foot' not in the tree.
  const std::map<std::string, bool> urdfdomAccepts = {
      {"bad_number.urdf", false},
      {"dangling_parent.urdf", false},
      {"duplicate_link.urdf", false},
      {"unknown_joint_type.urdf", false},
      {"missing_inertial.urdf", true},
      {"negative_mass.urdf", true},
      {"unsupported_joint_type.urdf", true},
      {"zero_axis.urdf", true},
  };
  int accepted = 0;
  for (const auto& [file, accepts] : urdfdomAccepts) {
    const std::string path = std::string(AEGSBFN_TEST_DATA_DIR) + "/urdf/" + file;
    INFO(path);
    const std::string text = readAll(path);
    CHECK_THROWS_WITH(aegsbfn::parseUrdf(text, path), Catch::StartsWith(path + ": "));
    const bool theirs = urdfdomModel(text) != nullptr;
    CHECK(theirs == accepts);
    accepted += theirs ? 1 : 0;
  }
  CHECK(accepted == 4);  // and cycle.urdf, the fifth (see above)
}
