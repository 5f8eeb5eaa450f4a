// The front view of the 3-D stamping trajectory: FrontKinematics on the
// HOAP-1 URDF against hand-computed points (straight legs, a hip roll, level
// feet) and a brute-force product of elementary rotations for random
// postures; trajectory rows in the TrajectoryRecorder format; the snapshot
// SVG; and aegsbfn-plot --trajectory telling a 3-D file from a sagittal one.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "aegsbfn/simbody/urdf_reader.hpp"
#include "front_figure.hpp"
#include "stamping_figures.hpp"
#include "test_types.hpp"
#include "tools_test_support.hpp"
#include "xml_checker.hpp"

using namespace aegsbfn::tools;
using aegsbfn::test::fixtureRuns;
using aegsbfn::test::quoted;
using aegsbfn::test::readFile;
using aegsbfn::test::runCommand;
using aegsbfn::test::ScratchDir;
using aegsbfn::test::writeFile;
using aegsbfn::test::XmlChecker;
using Catch::Matchers::Contains;

namespace {

using LegAngles = FrontKinematics::LegAngles;

const FrontKinematics& hoap1() {
  static const FrontKinematics fk(
      aegsbfn::readUrdf(std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf"));
  return fk;
}

/// The knee, ankle and sole of one HOAP-1 leg in the pelvis frame, from the
/// published numbers (hip centre y +-0.039, thigh 0.097, shank 0.100, sole
/// 0.040 below the ankle; axes z x y y y x), by products of rotations.
std::array<Eigen::Vector3d, 3> bruteForceLeg(int side, const LegAngles& q) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Vector3d hip(0, side == 0 ? -0.039 : 0.039, 0);
  const Eigen::Matrix3d thigh =
      (AngleAxisd(q[0], Vector3d::UnitZ()) * AngleAxisd(q[1], Vector3d::UnitX()) *
       AngleAxisd(q[2], Vector3d::UnitY()))
          .toRotationMatrix();
  const Vector3d knee = hip + thigh * Vector3d(0, 0, -0.097);
  const Eigen::Matrix3d shank = thigh * AngleAxisd(q[3], Vector3d::UnitY()).toRotationMatrix();
  const Vector3d ankle = knee + shank * Vector3d(0, 0, -0.100);
  const Eigen::Matrix3d foot =
      shank * (AngleAxisd(q[4], Vector3d::UnitY()) * AngleAxisd(q[5], Vector3d::UnitX()))
                  .toRotationMatrix();
  return {knee, ankle, ankle + foot * Vector3d(0, 0, -0.040)};
}

void checkPoint(FrontFigure::Point p, double y, double z) {
  CHECK(p.y == Approx(y).margin(1e-12));
  CHECK(p.z == Approx(z).margin(1e-12));
}

/// A trajectory in the TrajectoryRecorder format of the 3-D plant: t, base
/// pose, the 12 leg joints, a contact flag; rows of (t, base, q right, q left).
std::string trajectoryCsv(const std::vector<std::array<double, 19>>& rows) {
  std::ostringstream s;
  s << "t,base_x,base_y,base_z,base_roll,base_pitch,base_yaw";
  for (const char* side : {"r_", "l_"})
    for (const char* j : {"hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"})
      s << ',' << side << j;
  s << ",floor_r_foot_link\n";
  s.precision(17);
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) s << (i ? "," : "") << r[i];
    s << ",1\n";
  }
  return s.str();
}

}  // namespace

TEST_CASE("FrontKinematics places the HOAP-1 legs and trunk at known angles", "[tools][front]") {
  const FrontKinematics& fk = hoap1();
  CHECK(fk.legs()[0].joints()[1].name == "r_hip_roll");
  CHECK(fk.legs()[1].joints()[5].name == "l_ankle_roll");
  // Straight legs, pelvis at the origin: every point below its hip centre.
  const FrontFigure f =
      fk.pose(Eigen::Isometry3d::Identity(), {LegAngles::Zero(), LegAngles::Zero()});
  for (int s = 0; s < 2; ++s) {
    const double y = s == 0 ? -0.039 : 0.039;
    const FrontFigure::Leg& leg = f.legs[std::size_t(s)];
    checkPoint(leg.hip, y, 0.0);
    checkPoint(leg.knee, y, -0.097);
    checkPoint(leg.ankle, y, -0.197);
    checkPoint(leg.sole, y, -0.237);
    checkPoint(leg.soleRight, y - 0.0325, -0.237);
    checkPoint(leg.soleLeft, y + 0.0325, -0.237);
  }
  checkPoint(f.pelvis, 0.0, 0.0);
  checkPoint(f.chest, 0.0, 0.114);
  checkPoint(f.neck, 0.0, 0.150);
  checkPoint(f.shoulders[0], -0.09, 0.150);
  checkPoint(f.shoulders[1], 0.09, 0.150);

  // Right hip roll phi, hip pitch theta, knee kappa, the foot kept level
  // (ankle pitch -(theta + kappa), ankle roll -phi): the ankle is h = 0.097
  // cos theta + 0.100 cos(theta + kappa) from the hip centre along the
  // rolled leg, and the sole 0.040 straight below it.
  const double phi = 0.2, theta = -0.4, kappa = 0.8;
  LegAngles q;
  q << 0.0, phi, theta, kappa, -(theta + kappa), -phi;
  Eigen::Isometry3d pelvis = Eigen::Isometry3d::Identity();
  pelvis.translation() = Eigen::Vector3d(0.01, 0.02, 0.2216);
  const FrontFigure g = fk.pose(pelvis, {q, LegAngles::Zero()});
  const double h = 0.097 * std::cos(theta) + 0.100 * std::cos(theta + kappa);
  const FrontFigure::Leg& r = g.legs[0];
  checkPoint(r.hip, 0.02 - 0.039, 0.2216);
  checkPoint(r.knee, 0.02 - 0.039 + 0.097 * std::cos(theta) * std::sin(phi),
             0.2216 - 0.097 * std::cos(theta) * std::cos(phi));
  checkPoint(r.ankle, 0.02 - 0.039 + h * std::sin(phi), 0.2216 - h * std::cos(phi));
  checkPoint(r.sole, r.ankle.y, r.ankle.z - 0.040);
  checkPoint(r.soleRight, r.sole.y - 0.0325, r.sole.z);
  checkPoint(r.soleLeft, r.sole.y + 0.0325, r.sole.z);
  checkPoint(g.legs[1].sole, 0.02 + 0.039, 0.2216 - 0.237);

  // Random postures and pelvis poses against the brute-force product.
  const std::uint64_t seed = aegsbfn::test::testSeed(20240612);
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  for (int k = 0; k < 30; ++k) {
    std::array<LegAngles, 2> qs;
    for (auto& v : qs)
      for (int i = 0; i < 6; ++i) v[i] = angle(rng);
    aegsbfn::Pose base;
    base.xyz = Eigen::Vector3d(angle(rng), angle(rng), 0.2 + 0.1 * angle(rng));
    base.rpy = 0.3 * Eigen::Vector3d(angle(rng), angle(rng), angle(rng));
    const FrontFigure ff = fk.pose(base.transform(), qs);
    for (int s = 0; s < 2; ++s) {
      const auto pts = bruteForceLeg(s, qs[std::size_t(s)]);
      const FrontFigure::Point got[3] = {ff.legs[std::size_t(s)].knee,
                                         ff.legs[std::size_t(s)].ankle,
                                         ff.legs[std::size_t(s)].sole};
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d w = base.transform() * pts[std::size_t(i)];
        CHECK(got[i].y == Approx(w.y()).margin(1e-12));
        CHECK(got[i].z == Approx(w.z()).margin(1e-12));
      }
    }
  }
}

TEST_CASE("FrontKinematics reads rows of a 3-D trajectory and names a missing column",
          "[tools][front]") {
  ScratchDir dir("front-rows");
  const auto file = dir.path() / "trajectory-trial-00001.csv";
  // Row 1: pelvis 0.2216 m up, rolled 0.1 rad; left hip roll 0.2 rad.
  writeFile(
      file,
      trajectoryCsv({{0, 0, 0, 0.237, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                     {0.01, 0.01, 0.02, 0.2216, 0.1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.2, 0, 0, 0, 0}}));
  const Trajectory t(file.string());
  CHECK(isFrontViewTrajectory(t));
  const FrontFigure up = hoap1().fromRow(t, 0);
  checkPoint(up.legs[0].sole, -0.039, 0.0);
  checkPoint(up.legs[1].sole, 0.039, 0.0);
  const FrontFigure f = hoap1().fromRow(t, 1);
  // The left leg, 0.237 m long, is at roll 0.1 + 0.2 from a hip centre that
  // is the pelvis rolled by 0.1.
  const double hy = 0.02 + 0.039 * std::cos(0.1), hz = 0.2216 + 0.039 * std::sin(0.1);
  checkPoint(f.legs[1].hip, hy, hz);
  checkPoint(f.legs[1].sole, hy + 0.237 * std::sin(0.3), hz - 0.237 * std::cos(0.3));

  const Trajectory sagittal(
      (fixtureRuns() / "standup" / "ae" / "seed-000" / "trajectory-trial-00025.csv").string());
  CHECK_FALSE(isFrontViewTrajectory(sagittal));

  std::string text = readFile(file);
  text.replace(text.find(",l_knee,"), 8, ",l_kneeX,");
  writeFile(file, text);
  CHECK_THROWS_WITH(hoap1().fromRow(Trajectory(file.string()), 0),
                    Contains(file.string()) && Contains("'l_knee'"));
  aegsbfn::RobotModel armless =
      aegsbfn::readUrdf(std::string(AEGSBFN_MODEL_DIR) + "/hoap1/hoap1.urdf");
  armless.name = "armless";
  for (auto& j : armless.joints)
    if (j.name == "l_shoulder_pitch") j.name = "l_shoulder";
  CHECK_THROWS_WITH(FrontKinematics(armless),
                    Contains("model 'armless' has no joint 'l_shoulder_pitch'"));
}

TEST_CASE("Front-view snapshots: a leg line of 8 points per time, trunk and soles",
          "[tools][front][figures]") {
  ScratchDir dir("front-svg");
  const auto file = dir.path() / "trajectory-trial-00042.csv";
  std::vector<std::array<double, 19>> rows;
  for (int i = 0; i <= 100; ++i) {
    std::array<double, 19> r{};
    r[0] = 0.01 * i;
    r[3] = 0.2216;
    r[8] = 0.1 * std::sin(0.05 * i);  // right hip roll
    rows.push_back(r);
  }
  writeFile(file, trajectoryCsv(rows));
  const Trajectory t(file.string());
  std::vector<double> skipped;
  std::string why;
  const auto plot = frontStickFigure(t, hoap1(), {0, 0.5, 1.0, 3.0}, skipped, why);
  REQUIRE(plot);
  CHECK(skipped == std::vector<double>{3.0});
  const auto svg = XmlChecker::parse(plot->render());
  CHECK_THAT(svg->all("title")[0]->text, Contains("Front view of trajectory-trial-00042.csv"));
  std::size_t labelled = 0, unlabelled = 0;
  for (const auto* p : svg->all("polyline")) {
    std::istringstream in(*p->attribute("points"));
    std::size_t n = 0;
    for (std::string pair; in >> pair;) ++n;
    if (p->attribute("data-series")->empty()) {
      ++unlabelled;
      CHECK((n == 5 || n == 2));  // trunk, sole, floor
    } else {
      ++labelled;
      CHECK(n == 8);
    }
  }
  CHECK(labelled == 3);
  CHECK(unlabelled == 3 * 3 + 1);
  CHECK_FALSE(frontStickFigure(t, hoap1(), {5, 6}, skipped, why));
  CHECK_THAT(why, Contains("no snapshot time"));
}

TEST_CASE("aegsbfn-plot --trajectory draws the front view of a 3-D trajectory",
          "[tools][front][programs]") {
  ScratchDir dir("plot-front");
  const auto file = dir.path() / "trajectory-trial-00003.csv";
  writeFile(file, trajectoryCsv({{0, 0, 0, 0.237, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                                 {1, 0, 0, 0.237, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}));
  const auto sagittal =
      fixtureRuns() / "standup" / "ae" / "seed-000" / "trajectory-trial-00025.csv";
  const auto figs = dir.path() / "figs";
  const auto r =
      runCommand(std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(figs) + " --trajectory " +
                     quoted(file) + " --trajectory " + quoted(sagittal) + " --snapshots 0,1",
                 dir.path());
  INFO(r.output);
  REQUIRE(r.exitCode == 0);
  const auto front = XmlChecker::parse(readFile(figs / "front-trajectory-trial-00003.svg"));
  CHECK(front->all("polyline").size() == 2 * 4 + 1);
  REQUIRE_NOTHROW(XmlChecker::parse(readFile(figs / "stick-trajectory-trial-00025.svg")));

  const auto none = dir.path() / "none";
  std::string text = readFile(file);
  text.replace(text.find("base_roll"), 9, "base_rol");
  writeFile(file, text);
  auto b = runCommand(std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(none) + " --trajectory " +
                          quoted(sagittal) + " --trajectory " + quoted(file),
                      dir.path());
  CHECK(b.exitCode == 1);
  CHECK_THAT(b.output, Contains(file.string()) && Contains("'base_roll'"));
  CHECK_FALSE(std::filesystem::exists(none));
  writeFile(file, "");
  b = runCommand(
      std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(none) + " --trajectory " + quoted(file),
      dir.path());
  CHECK(b.exitCode == 1);
  CHECK_THAT(b.output, Contains(file.string() + ": no header row"));
  writeFile(file, trajectoryCsv({{0, 0, 0, 0.237, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}));
  b = runCommand(std::string(AEGSBFN_PLOT_EXE) + " --out " + quoted(none) + " --trajectory " +
                     quoted(file) + " --model " + quoted(dir.path() / "no.urdf"),
                 dir.path());
  CHECK(b.exitCode == 1);
  CHECK_THAT(b.output, Contains((dir.path() / "no.urdf").string()));
  CHECK_FALSE(std::filesystem::exists(none));
}
