// SagittalHumanoid (legs lumped, planar) on models/hoap1/hoap1.urdf and
// chair.urdf: staying seated, toppling under a push,
// torque limits at every step, determinism, S18 command rejection, CSV.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "aegsbfn/simbody/sagittal_humanoid.hpp"
#include "aegsbfn/simbody/trajectory_recorder.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"
#include "test_types.hpp"

using namespace aegsbfn;

namespace {

const RobotModel& hoap1() {
  static const RobotModel m = readUrdf(AEGSBFN_MODEL_DIR "/hoap1/hoap1.urdf");
  return m;
}

SagittalHumanoidOptions chairOptions() {
  SagittalHumanoidOptions o;
  o.plant.chair = ChairSeat::fromModel(readUrdf(AEGSBFN_MODEL_DIR "/hoap1/chair.urdf"));
  return o;
}

/// Random-walk targets (+-step rad per control step within +-range of the
/// start posture), the exploration the learner does.
struct RandomWalk {
  std::mt19937_64 rng;
  Eigen::Vector3d start, now;
  double step, range;
  Eigen::VectorXd lo, hi;
  RandomWalk(std::uint64_t seed, const PlantCore& plant, const Eigen::Vector3d& s, double stepRad,
             double rangeRad)
      : rng(seed),
        start(s),
        now(s),
        step(stepRad),
        range(rangeRad),
        lo(plant.lowerLimits()),
        hi(plant.upperLimits()) {}
  const Eigen::Vector3d& next() {
    std::uniform_real_distribution<double> u(-step, step);
    for (int i = 0; i < 3; ++i)
      now[i] =
          std::clamp(std::clamp(now[i] + u(rng), start[i] - range, start[i] + range), lo[i], hi[i]);
    return now;
  }
};

/// Scripted stand-up (models/hoap1/README.md, "Seated geometry"): over
/// the first second the hip flexes to -2.0 rad and the ankle to -0.44 rad
/// (trunk lean ~0.46 rad, the hip limit allows no more); over the next 2 s
/// knee and ankle extend linearly to 0 while the hip holds the trunk's world
/// pitch at lean (1 - s^2), s the extension progress; then legs straight.
Eigen::Vector3d scriptedStandUp(double t, const Eigen::Vector3d& seated) {
  const Eigen::Vector3d lean(-2.0, seated[1], -0.44);
  const double a = std::clamp(t, 0.0, 1.0), s = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
  if (a < 1.0) return (1.0 - a) * seated + a * lean;
  const double pitch =
      -lean.sum() * (1.0 - s * s);  // trunk pitch = -(hip + knee + ankle), feet flat
  const double knee = (1.0 - s) * lean[1], ankle = (1.0 - s) * lean[2];
  return {std::max(-pitch - knee - ankle, -2.0), knee, ankle};
}

}  // namespace

TEST_CASE("SagittalHumanoid: the chair file gives the seat", "[simbody][plant]") {
  const ChairSeat seat = chairOptions().plant.chair;
  CHECK(seat.present);
  CHECK(seat.height == Approx(0.108));
  CHECK(seat.xMin == Approx(-0.150));
  CHECK(seat.xMax == Approx(0.0).margin(1e-12));
  CHECK(seat.yMax == Approx(0.065));
}

TEST_CASE("SagittalHumanoid: lumped segments keep the model's mass", "[simbody][plant]") {
  const PlantBlueprint bp = makeSagittalBlueprint(hoap1());
  REQUIRE(bp.bodies.size() == 4);
  double total = 0.0;
  for (const auto& b : bp.bodies) total += b.mass;
  CHECK(total == Approx(hoap1().totalMass()).epsilon(1e-12));
  // Left + right thighs, shanks, feet+ankle links (URDF masses).
  CHECK(bp.bodies[1].mass == Approx(2 * 0.4815).epsilon(1e-3));
  CHECK(bp.bodies[2].mass == Approx(2 * 0.2914).epsilon(1e-3));
  CHECK(bp.bodies[3].mass == Approx(2 * (0.3067 + 0.0204)).epsilon(1e-3));
  REQUIRE(bp.servos.size() == 3);
  CHECK(bp.servos[0].limits.effort == Approx(6.0));  // 2 x 3.0 N m
  CHECK(bp.servos[1].limits.effort == Approx(9.0));  // 2 x 4.5 N m
  CHECK(bp.servos[1].limits.lower == 0.0);
}

TEST_CASE("SagittalHumanoid: armature adds a rotor disc per motor about each pin axis",
          "[simbody][plant]") {
  // Oracle: a thin disc of axial inertia J per motor, J/2 across; the lumped
  // pins stand for two motors and turn about world y (the segments' y axis).
  const auto inertiaAboutOrigin = [](double armature, int body) {
    SagittalHumanoidOptions o = chairOptions();
    o.plant.armature = armature;
    const SagittalHumanoid plant(hoap1(), o);
    const SimTK::Inertia i =
        plant.mobilizedBody(body).getBodyMassProperties(plant.state()).calcInertia();
    return i.getMoments();
  };
  const double j = 0.01;
  for (int body = 1; body <= 3; ++body) {
    INFO("body " << body);
    const SimTK::Vec3 d = inertiaAboutOrigin(j, body) - inertiaAboutOrigin(0.0, body);
    CHECK(d[0] == Approx(2 * j / 2).epsilon(1e-9));
    CHECK(d[1] == Approx(2 * j).epsilon(1e-9));
    CHECK(d[2] == Approx(2 * j / 2).epsilon(1e-9));
  }
  const SimTK::Vec3 trunk = inertiaAboutOrigin(j, 0) - inertiaAboutOrigin(0.0, 0);
  CHECK(trunk.norm() == Approx(0.0).margin(1e-15));
}

TEST_CASE("SagittalHumanoid: ramped targets keep the servo torque continuous", "[simbody][plant]") {
  for (const bool ramp : {true, false}) {
    INFO("rampTargets " << ramp);
    SagittalHumanoidOptions o = chairOptions();
    o.plant.rampTargets = ramp;
    SagittalHumanoid plant(hoap1(), o);
    const Eigen::Vector3d seated = plant.sagittalOptions().initialAngles;
    REQUIRE(plant.step(seated));
    Eigen::VectorXd before, after, target;
    plant.servoTorques(before);
    const Eigen::Vector3d jump = seated + Eigen::Vector3d(-0.05, 0.02, 0.01);
    REQUIRE(plant.setTargets(jump));
    plant.servoTorques(after);
    plant.targets(target);
    CHECK((target - jump).norm() == 0.0);
    for (int i = 0; i < 3; ++i) {
      // Without the ramp the torque jumps by kp * delta (nothing saturates here).
      const double kp =
          plant.options().gainsFor(plant.jointNames()[static_cast<std::size_t>(i)]).kp;
      CHECK(after[i] - before[i] == Approx(ramp ? 0.0 : kp * (jump[i] - seated[i])).margin(1e-12));
    }
  }
}

TEST_CASE("SagittalHumanoid: seated with constant targets stays seated 10 s", "[simbody][plant]") {
  SagittalHumanoid plant(hoap1(), chairOptions());
  const SagittalObservation start = plant.observe();
  REQUIRE(start.onSeat);
  REQUIRE(start.feetOnFloor);
  const Eigen::Vector3d targets = plant.sagittalOptions().initialAngles;
  double maxPitchChange = 0.0;
  for (int k = 0; k < 1000; ++k) {
    REQUIRE(plant.step(targets));
    const SagittalObservation o = plant.observe();
    REQUIRE(o.onSeat);
    REQUIRE(o.feetOnFloor);
    REQUIRE_FALSE(o.otherOnFloor);
    maxPitchChange = std::max(maxPitchChange, std::abs(o.trunkPitch - start.trunkPitch));
  }
  const SagittalObservation end = plant.observe();
  INFO("hip moved " << (end.hip - start.hip).norm() * 1e3 << " mm, pitch " << start.trunkPitch
                    << " -> " << end.trunkPitch << ", largest change " << maxPitchChange);
  CHECK((end.hip - start.hip).norm() < 5e-3);
  CHECK(maxPitchChange < 0.01);
}

TEST_CASE("SagittalHumanoid: the scripted stand-up stands within the URDF torque limits",
          "[simbody][plant]") {
  SagittalHumanoid plant(hoap1(), chairOptions());
  const Eigen::Vector3d seated = plant.sagittalOptions().initialAngles;
  const Eigen::VectorXd& limit = plant.effortLimits();
  const double standingChest = 0.351;  // chest IMU above the floor, legs straight (URDF)
  Eigen::VectorXd tau;
  for (int k = 0; k < 600; ++k) {
    REQUIRE(plant.step(scriptedStandUp(0.01 * (k + 1), seated)));
    plant.servoTorques(tau);
    for (int i = 0; i < 3; ++i) REQUIRE(std::abs(tau[i]) <= limit[i]);
    const SagittalObservation o = plant.observe();
    REQUIRE_FALSE(o.otherOnFloor);
    REQUIRE(o.feetOnFloor);
    if (k >= 400) {  // the last 2 s: standing, balanced, off the seat
      INFO("t " << plant.time() << " pitch " << o.trunkPitch << " chest " << o.chestHeight);
      REQUIRE_FALSE(o.onSeat);
      REQUIRE(std::abs(o.trunkPitch) < 0.2);
      REQUIRE(std::abs(o.trunkPitchRate) < 0.05);
      REQUIRE(std::abs(o.chestHeight - standingChest) < 0.01);
    }
  }
}

TEST_CASE("SagittalHumanoid: a push topples it off the chair", "[simbody][plant]") {
  SagittalHumanoid plant(hoap1(), chairOptions());
  const Eigen::Vector3d targets = plant.sagittalOptions().initialAngles;
  const Eigen::Vector3d head(0.0, 0.0, 0.2125);  // head sphere centre, trunk frame
  for (int k = 0; k < 400; ++k) {
    if (k == 100) plant.setPush(0, head, Eigen::Vector3d(30.0, 0.0, 0.0));
    if (k == 130) plant.clearPush();
    REQUIRE(plant.step(targets));
  }
  const SagittalObservation o = plant.observe();
  INFO("hip " << o.hip.transpose() << ", pitch " << o.trunkPitch << ", seat " << o.onSeat);
  CHECK_FALSE(o.onSeat);
  CHECK(o.otherOnFloor);
  CHECK(o.trunkPitch > 1.0);  // fell forward
}

TEST_CASE("SagittalHumanoid: servo torque never exceeds the effort limit", "[simbody][plant]") {
  const std::uint64_t seed = test::testSeed(20070914);
  INFO("seed " << seed);
  SagittalHumanoid plant(hoap1(), chairOptions());
  RandomWalk walk(seed, plant, plant.sagittalOptions().initialAngles, 0.2, 0.8);
  Eigen::VectorXd tau;
  Eigen::Vector3d peak = Eigen::Vector3d::Zero();
  const Eigen::VectorXd& limit = plant.effortLimits();
  for (int k = 0; k < 300; ++k) {
    REQUIRE(plant.step(walk.next()));
    plant.servoTorques(tau);
    for (int i = 0; i < 3; ++i) {
      REQUIRE(std::abs(tau[i]) <= limit[i]);
      peak[i] = std::max(peak[i], std::abs(tau[i]));
    }
  }
  INFO("peak torques " << peak.transpose() << " limits " << limit.transpose());
  CHECK(peak[0] == limit[0]);  // the hip saturates, so the clamp is exercised
}

TEST_CASE("SagittalHumanoid: same commands give bit-identical trajectories", "[simbody][plant]") {
  const std::uint64_t seed = test::testSeed(20070914);
  INFO("seed " << seed);
  SagittalHumanoid a(hoap1(), chairOptions()), b(hoap1(), chairOptions());
  const auto run = [&](SagittalHumanoid& p) {
    RandomWalk walk(seed, p, p.sagittalOptions().initialAngles, 0.02, 0.5);
    std::vector<double> trace;
    for (int k = 0; k < 300; ++k) {
      REQUIRE(p.step(walk.next()));
      const SimTK::Vector& q = p.state().getQ();
      for (int i = 0; i < q.size(); ++i) trace.push_back(q[i]);
    }
    return trace;
  };
  const std::vector<double> first = run(a);
  CHECK(run(b) == first);
  REQUIRE(a.reset());
  CHECK(a.time() == 0.0);
  CHECK(run(a) == first);
}

TEST_CASE("SagittalHumanoid: NaN and out-of-range targets are rejected before integration",
          "[simbody][plant]") {
  SagittalHumanoid plant(hoap1(), chairOptions());
  const Eigen::Vector3d targets = plant.sagittalOptions().initialAngles;
  REQUIRE(plant.step(targets));
  const SimTK::Vector q = plant.state().getQ(), u = plant.state().getU();
  Eigen::VectorXd before;
  plant.targets(before);

  const HardwareStatus nan =
      plant.step(Eigen::Vector3d(targets[0], std::numeric_limits<double>::quiet_NaN(), targets[2]));
  CHECK(nan.code == HardwareStatusCode::NonFiniteCommand);
  CHECK(nan.detail == "target position[1] is nan");
  const HardwareStatus range = plant.step(Eigen::Vector3d(targets[0], targets[1], 1.5));
  CHECK(range.code == HardwareStatusCode::OutOfRange);
  CHECK(range.joint == 2);
  CHECK(range.detail.find("target position[2] = 1.5 rad is outside [-1.04") != std::string::npos);

  CHECK(plant.time() == 0.01);
  CHECK(plant.stepCount() == 1);
  for (int i = 0; i < q.size(); ++i) CHECK(plant.state().getQ()[i] == q[i]);
  for (int i = 0; i < u.size(); ++i) CHECK(plant.state().getU()[i] == u[i]);
  Eigen::VectorXd after;
  plant.targets(after);
  CHECK(after == before);
}

TEST_CASE("SagittalHumanoid: pressures sum to the feet's floor load, CSV export",
          "[simbody][plant]") {
  SagittalHumanoid plant(hoap1(), chairOptions());
  Eigen::VectorXd p;
  plant.pressures(p);
  double feet = 0.0;
  for (const auto& c : plant.contacts())
    if (plant.sphereBody(c.sphere) == 3 && c.surface == PenaltyContactForce::Surface::Floor)
      feet += c.force[2];
  REQUIRE(p.size() == 8);
  CHECK(p.sum() == Approx(feet).epsilon(1e-12));
  CHECK(p.head<4>().sum() == Approx(p.tail<4>().sum()).epsilon(1e-12));  // lumped: split evenly

  TrajectoryRecorder rec(plant, 11);
  rec.record(plant);
  for (int k = 0; k < 10; ++k) {
    REQUIRE(plant.step(plant.sagittalOptions().initialAngles));
    rec.record(plant);
  }
  const std::string path = "test_plant_sagittal_trajectory.csv";
  rec.writeCsv(path);
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  CHECK(header ==
        "t,base_x,base_y,base_z,base_roll,base_pitch,base_yaw,hip_pitch,knee,ankle_pitch,"
        "floor_trunk,floor_thighs,floor_shanks,floor_feet,seat_trunk,seat_thighs,seat_shanks,seat_"
        "feet");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  CHECK(rows == 11);
  CHECK(rec.rows().back()[0] == Approx(0.1));
  CHECK(rec.rows().back()[15] == 1.0);  // thighs on the seat
  std::remove(path.c_str());
  CHECK_THROWS_WITH(rec.writeCsv("/nonexistent-dir/x.csv"),
                    "TrajectoryRecorder: cannot open '/nonexistent-dir/x.csv' for writing");
}
