// Specification of aegsbfn::parseUrdf / readUrdf: a hand-written URDF gives
// exactly the expected RobotModel, and every malformed or unsupported input
// (the fixtures in tests/data/urdf/ and inline strings) fails with a
// std::runtime_error naming the source, the element and the problem.
#include <catch2/catch.hpp>

#include <string>

#include "aegsbfn/simbody/urdf_reader.hpp"

namespace {

using aegsbfn::CollisionShape;
using aegsbfn::Joint;
using aegsbfn::RobotModel;
using Catch::Matchers::Contains;

std::string fixture(const std::string& name) {
  return std::string(AEGSBFN_TEST_DATA_DIR) + "/urdf/" + name;
}

const char* const kInertial =
    R"(<inertial><mass value="1"/)"
    R"(><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)";

/// A valid two-link robot with `extra` spliced in before </robot>.
std::string robotWith(
    const std::string& extra, const std::string& jointAttrs = R"(type="revolute")",
    const std::string& jointBody =
        R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/>)") {
  return std::string(R"(<robot name="r"><link name="base">)") + kInertial +
         R"(</link><link name="arm">)" + kInertial + R"(</link><joint name="j" )" + jointAttrs +
         R"(><parent link="base"/><child link="arm"/>)" + jointBody + "</joint>" + extra +
         "</robot>";
}

/// Requires parseUrdf(text) to throw std::runtime_error whose message
/// contains every one of the given parts.
void requireFailure(const std::string& text, std::initializer_list<const char*> parts) {
  try {
    (void)aegsbfn::parseUrdf(text, "inline.urdf");
    FAIL("parseUrdf accepted: " << text);
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    INFO("message: " << message);
    CHECK_THAT(message, Contains("inline.urdf: "));
    for (const char* p : parts) CHECK_THAT(message, Contains(p));
  }
}

}  // namespace

TEST_CASE("parseUrdf: a hand-written URDF round-trips to exactly the expected RobotModel",
          "[urdf][reader]") {
  const std::string text = R"(<?xml version="1.0"?>
<robot name="tiny">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base">
    <inertial>
      <origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.04" ixy="0.001" ixz="-0.002" iyy="0.05" iyz="0.003" izz="0.06"/>
    </inertial>
    <visual><geometry><mesh filename="ignored.dae"/></geometry></visual>
    <collision name="ball">
      <origin xyz="0 0 0.1"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.5 0 0" rpy="0 0 1.5"/>
      <geometry><box size="0.1 0.2 +0.3"/></geometry>
    </collision>
  </link>
  <link name="arm">
    <inertial>
      <mass value="0.5"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="2E-3" iyz="0" izz="2.5e-3"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0.1 0.2" rpy="0 0 -1"/>
    <axis xyz="0 3 4"/>
    <limit lower="-1.5" upper="2" effort="4.5" velocity="5"/>
    <dynamics damping="0.1"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="arm"/>
    <child link="tip"/>
    <origin xyz="0.3 0 0"/>
  </joint>
  <joint name="default_joint" type="revolute">
    <parent link="arm"/>
    <child link="hand"/>
    <limit effort="1" velocity="2"/>
  </joint>
  <link name="hand">
    <inertial>
      <mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
  <gazebo reference="base"><mu1>0.8</mu1></gazebo>
</robot>)";
  const RobotModel m = aegsbfn::parseUrdf(text, "tiny.urdf");
  CHECK(m.name == "tiny");
  REQUIRE(m.links.size() == 4);
  REQUIRE(m.joints.size() == 3);
  CHECK(m.links[0].name == "base");
  CHECK(m.links[1].name == "arm");
  CHECK(m.links[2].name == "tip");
  CHECK(m.links[3].name == "hand");

  const auto& base = m.links[0];
  REQUIRE(base.inertial);
  CHECK(base.inertial->mass == 2.5);
  CHECK(base.inertial->origin.xyz == Eigen::Vector3d(0.01, -0.02, 0.03));
  CHECK(base.inertial->origin.rpy == Eigen::Vector3d(0.1, 0.2, 0.3));
  Eigen::Matrix3d inertia;
  inertia << 0.04, 0.001, -0.002, 0.001, 0.05, 0.003, -0.002, 0.003, 0.06;
  CHECK(base.inertial->inertia == inertia);
  REQUIRE(base.collisions.size() == 2);
  CHECK(base.collisions[0].type == CollisionShape::Type::Sphere);
  CHECK(base.collisions[0].name == "ball");
  CHECK(base.collisions[0].radius == 0.02);
  CHECK(base.collisions[0].origin.xyz == Eigen::Vector3d(0, 0, 0.1));
  CHECK(base.collisions[0].origin.rpy == Eigen::Vector3d::Zero());
  CHECK(base.collisions[1].type == CollisionShape::Type::Box);
  CHECK(base.collisions[1].name.empty());
  CHECK(base.collisions[1].size == Eigen::Vector3d(0.1, 0.2, 0.3));
  CHECK(base.collisions[1].origin.xyz == Eigen::Vector3d(0.5, 0, 0));
  CHECK(base.collisions[1].origin.rpy == Eigen::Vector3d(0, 0, 1.5));

  REQUIRE(m.links[1].inertial);
  CHECK(m.links[1].inertial->mass == 0.5);
  CHECK(m.links[1].inertial->origin.xyz == Eigen::Vector3d::Zero());
  CHECK(m.links[1].inertial->inertia.diagonal() == Eigen::Vector3d(1e-3, 2e-3, 2.5e-3));
  CHECK(m.links[1].collisions.empty());
  CHECK_FALSE(m.links[2].inertial);

  const Joint& shoulder = m.joints[0];
  CHECK(shoulder.name == "shoulder");
  CHECK(shoulder.type == Joint::Type::Revolute);
  CHECK(shoulder.parent == "base");
  CHECK(shoulder.child == "arm");
  CHECK(shoulder.origin.xyz == Eigen::Vector3d(0, 0.1, 0.2));
  CHECK(shoulder.origin.rpy == Eigen::Vector3d(0, 0, -1));
  CHECK((shoulder.axis - Eigen::Vector3d(0, 0.6, 0.8)).norm() < 1e-15);  // normalised
  CHECK(shoulder.limits.lower == -1.5);
  CHECK(shoulder.limits.upper == 2.0);
  CHECK(shoulder.limits.effort == 4.5);
  CHECK(shoulder.limits.velocity == 5.0);

  const Joint& tip = m.joints[1];
  CHECK(tip.type == Joint::Type::Fixed);
  CHECK(tip.parent == "arm");
  CHECK(tip.child == "tip");
  CHECK(tip.origin.xyz == Eigen::Vector3d(0.3, 0, 0));

  // URDF defaults: axis 1 0 0, lower = upper = 0, identity origin.
  const Joint& dflt = m.joints[2];
  CHECK(dflt.axis == Eigen::Vector3d::UnitX());
  CHECK(dflt.limits.lower == 0.0);
  CHECK(dflt.limits.upper == 0.0);
  CHECK(dflt.limits.effort == 1.0);
  CHECK(dflt.limits.velocity == 2.0);
  CHECK(dflt.origin.xyz == Eigen::Vector3d::Zero());
  CHECK(dflt.origin.rpy == Eigen::Vector3d::Zero());

  CHECK(m.totalMass() == Approx(3.1).epsilon(1e-15));
  CHECK(m.pathBetween("base", "tip").size() == 2);
}

TEST_CASE("readUrdf: each malformed fixture fails naming the file, the element and the problem",
          "[urdf][reader]") {
  struct Case {
    const char* file;
    std::vector<const char*> parts;
  };
  const std::vector<Case> cases = {
      {"missing_inertial.urdf", {"link 'shin'", "missing <inertial>", "joint 'knee' is revolute"}},
      {"unknown_joint_type.urdf", {"joint 'knee'", "unknown joint type 'hinge'"}},
      {"unsupported_joint_type.urdf",
       {"joint 'wheel'", "joint type 'continuous' is not supported"}},
      {"negative_mass.urdf", {"link 'shin'", "mass must be finite and > 0, got -0.3"}},
      {"dangling_parent.urdf", {"joint 'knee'", "parent link 'thigh' does not exist"}},
      {"duplicate_link.urdf", {"link 'shin'", "duplicate link name"}},
      {"cycle.urdf", {"cycle", "'knee'", "'ankle'"}},
      {"bad_number.urdf", {"joint 'knee'", "'xyz' of <origin>", "'1.2.3' is not a number"}},
      {"zero_axis.urdf", {"joint 'knee'", "axis must be non-zero"}},
  };
  for (const auto& c : cases) {
    const std::string path = fixture(c.file);
    INFO(path);
    try {
      (void)aegsbfn::readUrdf(path);
      FAIL("readUrdf accepted " << path);
    } catch (const std::runtime_error& e) {
      const std::string message = e.what();
      INFO("message: " << message);
      CHECK_THAT(message, Contains(path + ": "));
      for (const char* p : c.parts) CHECK_THAT(message, Contains(p));
    }
  }
}

TEST_CASE("readUrdf: a missing file names the path", "[urdf][reader]") {
  CHECK_THROWS_WITH(aegsbfn::readUrdf("/nonexistent/robot.urdf"),
                    Contains("/nonexistent/robot.urdf") && Contains("cannot open"));
}

TEST_CASE("parseUrdf: XML and document-level errors", "[urdf][reader]") {
  requireFailure("<robot name='r'><link name='a'></robot>", {"not well-formed XML"});
  requireFailure("", {"not well-formed XML"});
  requireFailure("<model name='r'/>", {"root element is <model>, expected <robot>"});
  requireFailure("<robot><link name='a'>" + std::string(kInertial) + "</link></robot>",
                 {"robot: ", "missing the required attribute 'name'"});
  requireFailure("<robot name='r'/>", {"no <link> elements"});
}

TEST_CASE("parseUrdf: numbers, attributes and limits", "[urdf][reader]") {
  const std::string limit =
      R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/>)";
  requireFailure(
      robotWith("", R"(type="revolute")",
                R"(<axis xyz="0 1"/><limit lower="-1" upper="1" effort="2" velocity="3"/>)"),
      {"joint 'j'", "'xyz' of <axis>", "expected 3 numbers, got 2"});
  requireFailure(
      robotWith("", R"(type="revolute")",
                R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="nan" velocity="3"/>)"),
      {"joint 'j'", "'effort' of <limit>", "'nan' is not a finite number"});
  requireFailure(
      robotWith("", R"(type="revolute")",
                R"(<axis xyz="0 1 0"/><limit lower="1e" upper="1" effort="2" velocity="3"/>)"),
      {"joint 'j'", "'1e' is not a number"});
  requireFailure(
      robotWith("", R"(type="revolute")",
                R"(<axis xyz="0 1 0"/><limit lower="1" upper="-1" effort="2" velocity="3"/>)"),
      {"joint 'j'", "limit lower 1 > upper -1"});
  requireFailure(robotWith("", R"(type="revolute")",
                           R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="3"/>)"),
                 {"joint 'j'", "<limit> is missing the required attribute 'effort'"});
  requireFailure(robotWith("", R"(type="revolute")", R"(<axis xyz="0 1 0"/>)"),
                 {"joint 'j'", "needs a <limit>"});
  requireFailure(
      robotWith("", R"(type="revolute")",
                R"(<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="-2" velocity="3"/>)"),
      {"joint 'j'", "effort must be >= 0, got -2"});
  requireFailure(robotWith("", ""), {"joint 'j'", "missing the required attribute 'type'"});
  requireFailure(robotWith("", R"(type="prismatic")", limit),
                 {"joint 'j'", "'prismatic' is not supported"});
  requireFailure(robotWith("", R"(type="revolute")", limit + R"(<mimic joint="x"/>)"),
                 {"joint 'j'", "<mimic> is not supported"});
  requireFailure(
      robotWith(R"(<joint type="fixed"><parent link="arm"/><child link="base"/></joint>)"),
      {"joint #4 (unnamed)", "missing the required attribute 'name'"});
}

TEST_CASE("parseUrdf: inertial rules", "[urdf][reader]") {
  auto withArmInertial = [](const std::string& inertial) {
    return std::string(R"(<robot name="r"><link name="base">)") + kInertial +
           R"(</link><link name="arm">)" + inertial +
           R"(</link><joint name="j" type="fixed"><parent link="base"/><child link="arm"/)"
           R"(></joint></robot>)";
  };
  requireFailure(
      withArmInertial(R"(<inertial><mass value="0"/)"
                      R"(><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"),
      {"link 'arm'", "mass must be finite and > 0, got 0"});
  requireFailure(
      withArmInertial(R"(<inertial><mass value="1"/)"
                      R"(><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"),
      {"link 'arm'", "not positive definite"});
  requireFailure(
      withArmInertial(R"(<inertial><mass value="1"/)"
                      R"(><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"/></inertial>)"),
      {"link 'arm'", "triangle inequality"});
  requireFailure(
      withArmInertial(
          R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" iyy="1" iyz="0" izz="1"/)"
          R"(></inertial>)"),
      {"link 'arm'", "<inertia> is missing the required attribute 'ixz'"});
  requireFailure(
      withArmInertial(
          R"(<inertial><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)"),
      {"link 'arm'", "<inertial> is missing the required <mass>"});
  requireFailure(withArmInertial(std::string(kInertial) + kInertial),
                 {"link 'arm'", "2 <inertial> elements"});
  // A massless frame attached by a fixed joint is allowed ...
  const RobotModel ok = aegsbfn::parseUrdf(withArmInertial(""), "ok.urdf");
  CHECK_FALSE(ok.findLink("arm")->inertial);
  // ... but not as the root, nor as the parent of a revolute joint.
  requireFailure(R"(<robot name="r"><link name="base"/></robot>)",
                 {"link 'base'", "the root link needs mass"});
  requireFailure(withArmInertial("").substr(0, withArmInertial("").size() - 8) +
                     R"(<link name="hand">)" + kInertial +
                     R"(</link><joint name="wrist" type="revolute"><parent link="arm"/)"
                     R"(><child link="hand"/><limit effort="1" velocity="1"/></joint></robot>)",
                 {"link 'arm'", "parent of revolute joint 'wrist'"});
}

TEST_CASE("parseUrdf: collision geometry rules", "[urdf][reader]") {
  auto withCollision = [](const std::string& collision) {
    return std::string(R"(<robot name="r"><link name="base">)") + kInertial + collision +
           "</link></robot>";
  };
  requireFailure(
      withCollision(R"(<collision name="c"><geometry><cylinder radius="1" length="1"/></geometry>)"
                    R"(</collision>)"),
      {"link 'base'", "<collision> 'c'", "<cylinder> is not supported"});
  requireFailure(
      withCollision(R"(<collision><geometry><sphere radius="-0.1"/></geometry></collision>)"),
      {"link 'base'", "sphere radius must be > 0, got -0.1"});
  requireFailure(
      withCollision(R"(<collision><geometry><box size="0.1 0 0.1"/></geometry></collision>)"),
      {"link 'base'", "box sizes must be > 0"});
  requireFailure(withCollision(R"(<collision><geometry></geometry></collision>)"),
                 {"link 'base'", "exactly one shape element, it holds 0"});
  requireFailure(withCollision(R"(<collision><origin xyz="0 0 0"/></collision>)"),
                 {"link 'base'", "missing the required <geometry>"});
}

TEST_CASE("parseUrdf: tree rules", "[urdf][reader]") {
  const std::string links = std::string(R"(<robot name="r"><link name="a">)") + kInertial +
                            R"(</link><link name="b">)" + kInertial + R"(</link><link name="c">)" +
                            kInertial + "</link>";
  auto fixed = [](const char* name, const char* parent, const char* child) {
    return std::string(R"(<joint name=")") + name + R"(" type="fixed"><parent link=")" + parent +
           R"("/><child link=")" + child + R"("/></joint>)";
  };
  requireFailure(links + fixed("ab", "a", "b") + "</robot>",
                 {"more than one root link", "'a'", "'c'"});
  requireFailure(links + fixed("ab", "a", "b") + fixed("cb", "c", "b") + "</robot>",
                 {"link 'b'", "child of two joints, 'ab' and 'cb'"});
  requireFailure(
      links + fixed("ab", "a", "b") + fixed("bc", "b", "c") + fixed("ab", "a", "c") + "</robot>",
      {"joint 'ab'", "duplicate joint name"});
  requireFailure(links + fixed("ab", "a", "b") + fixed("cc", "c", "c") + "</robot>",
                 {"joint 'cc'", "its own parent"});
  requireFailure(links + fixed("ab", "a", "b") + fixed("bx", "b", "x") + "</robot>",
                 {"joint 'bx'", "child link 'x' does not exist"});
  // All problems of one file arrive in one message.
  requireFailure(
      links + fixed("ab", "a", "b") +
          R"(<joint name="j1" type="screw"><parent link="b"/><child link="c"/></joint>)" +
          R"(<link name="d"><inertial><mass value="-1"/></inertial></link></robot>)",
      {"joint 'j1': unknown joint type 'screw'", "link 'd': mass must be"});
  const RobotModel ok = aegsbfn::parseUrdf(
      links + fixed("ab", "a", "b") + fixed("bc", "b", "c") + "</robot>", "ok.urdf");
  CHECK(ok.pathBetween("a", "c").size() == 2);
}
