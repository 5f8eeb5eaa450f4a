// HumanoidPlant (3-D, floating base) on models/hoap1/hoap1.urdf: standing,
// free fall against 0.5 g t^2, sole pressure against the weight, the
// JointHardware protocol, command rejection and bad models.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "aegsbfn/simbody/humanoid_plant.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"

using namespace aegsbfn;

namespace {

const RobotModel& hoap1() {
  static const RobotModel m = readUrdf(AEGSBFN_MODEL_DIR "/hoap1/hoap1.urdf");
  return m;
}

/// One rigid link: a 0.5 kg sphere of radius 0.05 m, no joints.
RobotModel ball() {
  RobotModel m;
  m.name = "ball";
  Link l;
  l.name = "ball";
  Inertial in;
  in.mass = 0.5;
  in.inertia = Eigen::Matrix3d::Identity() * (0.4 * 0.5 * 0.05 * 0.05);
  l.inertial = in;
  CollisionShape s;
  s.radius = 0.05;
  l.collisions.push_back(s);
  m.links.push_back(l);
  return m;
}

}  // namespace

TEST_CASE("HumanoidPlant: HOAP-1 standing with constant targets stays upright 10 s",
          "[simbody][plant]") {
  HumanoidPlant plant(hoap1());
  REQUIRE(plant.numJoints() == 20);
  REQUIRE(plant.jointNames().front() == "r_hip_yaw");
  const Eigen::Matrix<double, 6, 1> start = plant.basePose();
  Eigen::VectorXd targets;
  plant.targets(targets);
  double maxTilt = 0.0;
  for (int k = 0; k < 1000; ++k) {
    REQUIRE(plant.setTargets(targets));
    REQUIRE(plant.advance());
    const ImuReading imu = plant.imu();
    maxTilt = std::max({maxTilt, std::abs(imu.pitch), std::abs(imu.roll)});
  }
  const Eigen::Matrix<double, 6, 1> end = plant.basePose();
  const double drift = (end.head<3>() - start.head<3>()).norm();
  INFO("base drift " << drift * 1e3 << " mm, max tilt " << maxTilt << " rad, chest "
                     << plant.chestHeight());
  CHECK(plant.time() == Approx(10.0));
  CHECK(drift < 5e-3);
  CHECK(maxTilt < 0.1);
  CHECK(plant.chestHeight() > 0.33);  // IMU 0.114 m above a 0.237 m hip
  const ContactFlags f = plant.contactFlags();
  for (Index b = 0; b < plant.numBodies(); ++b) {
    const std::string& n = plant.blueprint().bodies[static_cast<std::size_t>(b)].name;
    CHECK(f.floor[static_cast<std::size_t>(b)] == (n == "r_foot_link" || n == "l_foot_link"));
  }
}

TEST_CASE("HumanoidPlant: the eight sole pressures carry the robot's weight", "[simbody][plant]") {
  HumanoidPlant plant(hoap1());
  Eigen::VectorXd p;
  plant.pressures(p);
  REQUIRE(p.size() == 8);
  const double weight = hoap1().totalMass() * plant.options().gravity;
  INFO("pressures " << p.transpose() << ", weight " << weight);
  CHECK(p.minCoeff() >= 0.0);
  CHECK(p.sum() == Approx(weight).epsilon(0.02));  // settled: vertical contact force = weight
  CHECK(p.head<4>().sum() == Approx(p.tail<4>().sum()).epsilon(0.02));  // symmetric stance
  // The COM is behind the ankle, inside the rectangle: the back sensors (3, 4) carry more.
  CHECK(p[2] + p[3] > p[0] + p[1]);
}

TEST_CASE("HumanoidPlant: a dropped rigid body falls as 0.5 g t^2", "[simbody][plant]") {
  // A 4th-order integrator at tight accuracy is exact for constant
  // acceleration up to round-off; the default (semi-explicit Euler 2 at 1e-2)
  // must be within its accuracy of the fallen distance.
  const auto fall = [](PlantIntegrator integrator, double accuracy) {
    HumanoidPlantOptions o;
    o.posture.clear();
    o.imuFrame.clear();
    o.pressureSensors.clear();
    o.plant.settleTime = 0.0;
    o.plant.integrator = integrator;
    o.plant.accuracy = accuracy;
    o.initialBaseHeight = 1.0;
    HumanoidPlant plant(ball(), o);
    REQUIRE(plant.numJoints() == 0);
    const double g = plant.options().gravity;
    double worst = 0.0;
    for (int k = 0; k < 40; ++k) {  // 0.4 s: 0.78 m, still above the floor
      REQUIRE(plant.advance());
      const double t = plant.time();
      worst = std::max(worst, std::abs(plant.basePose()[2] - (1.0 - 0.5 * g * t * t)));
    }
    for (int k = 0; k < 200; ++k) REQUIRE(plant.advance());  // lands and comes to rest
    CHECK(plant.basePose()[2] == Approx(0.05).margin(1e-3));
    return worst;
  };
  const double exact = fall(PlantIntegrator::RungeKuttaMerson, 1e-8);
  const double fast = fall(PlantIntegrator::SemiExplicitEuler2, 1e-2);
  INFO("max |z - (z0 - g t^2 / 2)|: RKM 1e-8 " << exact << " m, SE-Euler2 1e-2 " << fast << " m");
  CHECK(exact < 1e-9);
  CHECK(fast < 0.02 * 0.5 * 9.80665 * 0.4 * 0.4);
}

TEST_CASE("HumanoidPlant: JointHardware protocol and command rejection", "[simbody][plant]") {
  HumanoidPlant plant(hoap1());
  JointState s;
  CHECK(plant.read(s).code == HardwareStatusCode::NotConfigured);
  REQUIRE(plant.configure());
  JointCommand c;
  c.positions = Eigen::VectorXd::Zero(20);
  CHECK(plant.write(c).code == HardwareStatusCode::NotActive);
  REQUIRE(plant.activate());
  REQUIRE(plant.read(s));
  CHECK(s.positions.size() == 20);
  CHECK(s.sequence == 0);
  Eigen::VectorXd hold;
  plant.targets(hold);
  c.positions = hold;
  REQUIRE(plant.write(c));
  REQUIRE(plant.advance());
  REQUIRE(plant.read(s));
  CHECK(s.sequence == 1);
  CHECK(s.timestamp == Approx(0.01));

  const SimTK::Vector q = plant.state().getQ(), u = plant.state().getU();
  c.positions[3] = std::numeric_limits<double>::quiet_NaN();
  const HardwareStatus bad = plant.step(c);
  CHECK(bad.code == HardwareStatusCode::NonFiniteCommand);
  CHECK(bad.joint == 3);
  CHECK(plant.time() == 0.01);
  CHECK(plant.stepCount() == 1);
  for (int i = 0; i < q.size(); ++i) CHECK(plant.state().getQ()[i] == q[i]);
  for (int i = 0; i < u.size(); ++i) CHECK(plant.state().getU()[i] == u[i]);

  c.positions = hold;
  c.positions[3] = 2.5;  // r_knee upper limit 2.094 rad
  const HardwareStatus range = plant.write(c);
  CHECK(range.code == HardwareStatusCode::OutOfRange);
  CHECK(range.detail.find("target position[3] = 2.5 rad is outside [0, 2.09") != std::string::npos);
  c.positions = hold;
  c.velocities = Eigen::VectorXd::Constant(20, 6.0);  // limit 5 rad/s
  CHECK(plant.write(c).code == HardwareStatusCode::OutOfRange);
  CHECK(plant.time() == 0.01);
}

TEST_CASE("HumanoidPlant: bad models fail with the link or joint named", "[simbody][plant]") {
  RobotModel m = hoap1();
  for (auto& l : m.links)
    if (l.name == "r_forearm_link") l.inertial.reset();
  CHECK_THROWS_WITH(makeFloatingBaseBlueprint(m),
                    Catch::Contains("link 'r_forearm_link' moves on its own joint but it and its "
                                    "fixed children have no mass"));
  RobotModel two = hoap1();
  two.links.push_back(Link{"stray", std::nullopt, {}});
  CHECK_THROWS_WITH(makeFloatingBaseBlueprint(two),
                    Catch::Contains("links 'base_link' and 'stray' both have no parent joint"));
  HumanoidPlantOptions o;
  o.posture = {{"no_such_joint", 0.1}};
  CHECK_THROWS_WITH(HumanoidPlant(hoap1(), o),
                    "HumanoidPlant: posture names unknown joint 'no_such_joint'");
  HumanoidPlantOptions bad;
  bad.plant.controlStep = -1.0;
  bad.plant.contact.friction = -0.5;
  CHECK_THROWS_WITH(HumanoidPlant(hoap1(), bad),
                    "PlantCore: controlStep must be finite and > 0, got -1; contact.friction "
                    "must be finite and >= 0, got -0.5");
  HumanoidPlantOptions rotor;
  rotor.plant.armature = -1e-3;
  CHECK_THROWS_WITH(HumanoidPlant(hoap1(), rotor),
                    "PlantCore: armature must be finite and >= 0, got -0.001");
  HumanoidPlantOptions loose;
  loose.plant.accuracy = 1.0;  // Simbody would abort the process on this
  CHECK_THROWS_WITH(HumanoidPlant(hoap1(), loose), "PlantCore: accuracy must be in (0, 1), got 1");
}
