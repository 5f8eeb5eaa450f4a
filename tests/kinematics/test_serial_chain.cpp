#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "aegsbfn/kinematics/serial_chain.hpp"
#include "kinematics_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::Tolerance;

namespace {

constexpr double pi = std::numbers::pi;

template <class Scalar>
double posTol() {
  return std::is_same_v<Scalar, float> ? 2e-6 : 1e-14;
}

template <class V>
Eigen::Vector3d d3(const V& v) {
  return v.template cast<double>();
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("2-link planar arm: forward kinematics matches hand-computed poses",
                        "[kinematics][chain]", aegsbfn::test::ChainConfigs<2>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  const auto arm = aegsbfn::test::planarArm<D, Scalar>({1.0, 0.5});
  auto ws = arm.makeWorkspace();
  using Q = Vector<Scalar, D>;
  Q q(2);
  q << Scalar(0), Scalar(0);
  CHECK((d3(arm.tipPosition(q, ws)) - Eigen::Vector3d(1.5, 0, 0)).norm() < posTol<Scalar>());
  q << Scalar(pi / 2), Scalar(-pi / 2);
  CHECK((d3(arm.tipPosition(q, ws)) - Eigen::Vector3d(0.5, 1.0, 0)).norm() < 10 * posTol<Scalar>());
  // 45 deg then 90 deg more: (cos45 + 0.5 cos135, sin45 + 0.5 sin135) = (sqrt2/4, 3 sqrt2/4).
  q << Scalar(pi / 4), Scalar(pi / 2);
  const double s2 = std::sqrt(2.0);
  CHECK((d3(arm.tipPosition(q, ws)) - Eigen::Vector3d(s2 / 4, 3 * s2 / 4, 0)).norm() <
        10 * posTol<Scalar>());
  // The tip frame turns by the sum of the angles about z.
  const Eigen::Matrix3d r = arm.forwardKinematics(q, ws).linear().template cast<double>();
  CHECK((r - Eigen::AngleAxisd(3 * pi / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix()).norm() <
        10 * posTol<Scalar>());
}

TEMPLATE_LIST_TEST_CASE("3-link planar arm: forward kinematics matches hand-computed poses",
                        "[kinematics][chain]", aegsbfn::test::ChainConfigs<3>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  const auto arm = aegsbfn::test::planarArm<D, Scalar>({0.3, 0.2, 0.1});
  auto ws = arm.makeWorkspace();
  Vector<Scalar, D> q(3);
  // Links point at 90, 180 and 270 degrees: (0 - 0.2 + 0, 0.3 + 0 - 0.1).
  q << Scalar(pi / 2), Scalar(pi / 2), Scalar(pi / 2);
  CHECK((d3(arm.tipPosition(q, ws)) - Eigen::Vector3d(-0.2, 0.2, 0)).norm() <
        10 * posTol<Scalar>());
  // Links at 0, -90, 0 degrees: (0.3 + 0 + 0.1, 0 - 0.2 + 0).
  q << Scalar(0), Scalar(-pi / 2), Scalar(pi / 2);
  CHECK((d3(arm.tipPosition(q, ws)) - Eigen::Vector3d(0.4, -0.2, 0)).norm() <
        10 * posTol<Scalar>());
  // The joint origins are the link starts.
  CHECK((ws.jointOrigins().col(2).template cast<double>() - Eigen::Vector3d(0.3, -0.2, 0)).norm() <
        10 * posTol<Scalar>());
  CHECK(arm.reach() == Approx(0.3 + 0.2 + 0.1).epsilon(1e-6));
}

TEMPLATE_LIST_TEST_CASE("HOAP-1 leg: forward kinematics at known angles",
                        "[kinematics][chain][hoap1]", aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  const double tol = 10 * posTol<Scalar>();
  for (LegSide side : {LegSide::Left, LegSide::Right}) {
    const double y = side == LegSide::Left ? 0.039 : -0.039;
    const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(side, LegDirection::PelvisToFoot);
    auto ws = leg.makeWorkspace();
    auto at = [&](double yaw, double roll, double pitch, double knee, double ap, double ar) {
      Vector<Scalar, D> q(6);
      q << Scalar(yaw), Scalar(roll), Scalar(pitch), Scalar(knee), Scalar(ap), Scalar(ar);
      return d3(leg.tipPosition(q, ws));
    };
    // Straight leg: the sole point is 0.097 + 0.100 + 0.040 = 0.237 m below the hip centre.
    CHECK((at(0, 0, 0, 0, 0, 0) - Eigen::Vector3d(0, y, -0.237)).norm() < tol);
    CHECK(ws.tip().linear().template cast<double>().isIdentity(1e-6));
    // Knee flexed 90 deg: the shank and foot point backward (-x).
    CHECK((at(0, 0, 0, pi / 2, 0, 0) - Eigen::Vector3d(-0.140, y, -0.097)).norm() < tol);
    // Hip flexed 90 deg (negative pitch): the whole leg points forward.
    CHECK((at(0, 0, -pi / 2, 0, 0, 0) - Eigen::Vector3d(0.237, y, 0)).norm() < tol);
    // Hip roll +30 deg moves the leg to the robot's left.
    CHECK((at(0, pi / 6, 0, 0, 0, 0) -
           Eigen::Vector3d(0, y + 0.237 * 0.5, -0.237 * std::sqrt(3.0) / 2))
              .norm() < tol);
    // Yaw acts before pitch: yaw +90 then hip flexion 90 points the leg to +y.
    CHECK((at(pi / 2, 0, -pi / 2, 0, 0, 0) - Eigen::Vector3d(0, y + 0.237, 0)).norm() < tol);
    // Yaw +90 with the knee flexed 90: "backward" in the turned leg is -y.
    CHECK((at(pi / 2, 0, 0, pi / 2, 0, 0) - Eigen::Vector3d(0, y - 0.140, -0.097)).norm() < tol);
    // The ankle pitch and roll axes are 0.040 above the sole point.
    CHECK((at(0, 0, 0, 0, pi / 2, 0) - Eigen::Vector3d(-0.040, y, -0.197)).norm() < tol);
    CHECK((at(0, 0, 0, 0, 0, pi / 2) - Eigen::Vector3d(0, y + 0.040, -0.197)).norm() < tol);
    // Knee 60 and ankle -60 keep the sole parallel to the ground.
    at(0, 0, 0, pi / 3, -pi / 3, 0);
    CHECK(ws.tip().linear().template cast<double>().isIdentity(1e-6));
  }
}

using RandomChainConfigs =
    std::tuple<aegsbfn::test::Config<1, float>, aegsbfn::test::Config<1, double>,
               aegsbfn::test::Config<3, float>, aegsbfn::test::Config<3, double>,
               aegsbfn::test::Config<7, float>, aegsbfn::test::Config<7, double>,
               aegsbfn::test::Config<Dynamic, float, 5>, aegsbfn::test::Config<Dynamic, double, 5>>;

TEMPLATE_LIST_TEST_CASE("Jacobian matches central finite differences on random chains",
                        "[kinematics][chain][jacobian]", RandomChainConfigs) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(611));
  const Scalar h = std::is_same_v<Scalar, float> ? Scalar(1e-3) : Scalar(1e-6);
  const double tol = Tolerance<Scalar>::finiteDifference;
  for (int trial = 0; trial < 20; ++trial) {
    const auto chain = aegsbfn::test::randomChain<D, Scalar>(rng, TestType::runtimeStateDim);
    auto ws = chain.makeWorkspace();
    const Vector<Scalar, D> q = aegsbfn::test::randomAngles(chain, rng);
    const Matrix<Scalar, 6, D> j = chain.spatialJacobian(q, ws);
    const Matrix<Scalar, 6, D> fd = aegsbfn::test::finiteDifferenceJacobian(chain, q, h);
    const double rel = double((j - fd).norm() / j.norm());
    INFO("trial " << trial << " relative error " << rel);
    CHECK(rel <= tol);
    // The linear-only call fills the same top rows.
    const Matrix<Scalar, 3, D> jl = chain.positionJacobian(q, ws);
    CHECK(double((jl - j.template topRows<3>()).norm()) <= 1e-6 * double(j.norm()));
  }
}

TEMPLATE_LIST_TEST_CASE("HOAP-1 leg Jacobians match finite differences in both directions",
                        "[kinematics][chain][jacobian][hoap1]", aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(612));
  const Scalar h = std::is_same_v<Scalar, float> ? Scalar(1e-3) : Scalar(1e-6);
  for (LegSide side : {LegSide::Left, LegSide::Right})
    for (LegDirection dir : {LegDirection::PelvisToFoot, LegDirection::FootToPelvis}) {
      const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(side, dir);
      auto ws = leg.makeWorkspace();
      for (int trial = 0; trial < 20; ++trial) {
        const Vector<Scalar, D> q = aegsbfn::test::randomAngles(leg, rng);
        const Matrix<Scalar, 6, D> j = leg.spatialJacobian(q, ws);
        const Matrix<Scalar, 6, D> fd = aegsbfn::test::finiteDifferenceJacobian(leg, q, h);
        const double rel = double((j - fd).norm() / j.norm());
        INFO("trial " << trial << " relative error " << rel);
        CHECK(rel <= Tolerance<Scalar>::finiteDifference);
      }
    }
}

TEMPLATE_LIST_TEST_CASE("A reversed chain gives the inverse tip frame with the angles reversed",
                        "[kinematics][chain]", aegsbfn::test::ChainConfigs<4>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(613));
  const double tol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-13;
  for (int trial = 0; trial < 10; ++trial) {
    const auto chain = aegsbfn::test::randomChain<D, Scalar>(rng, 4);
    const auto rev = chain.reversed();
    auto ws = chain.makeWorkspace();
    auto wsr = rev.makeWorkspace();
    const Vector<Scalar, D> q = aegsbfn::test::randomAngles(chain, rng);
    const Vector<Scalar, D> qr = q.reverse();
    const Eigen::Matrix4d forward = chain.forwardKinematics(q, ws).matrix().template cast<double>();
    const Eigen::Matrix4d backward =
        rev.forwardKinematics(qr, wsr).matrix().template cast<double>();
    CHECK((forward * backward - Eigen::Matrix4d::Identity()).norm() < tol);
    CHECK((rev.reversed().forwardKinematics(q, ws).matrix().template cast<double>() - forward)
              .norm() < tol);
  }
}

TEST_CASE("HOAP-1 foot-to-pelvis chain inverts the pelvis-to-foot chain", "[kinematics][hoap1]") {
  RandomStream rng(aegsbfn::test::testSeed(614));
  for (LegSide side : {LegSide::Left, LegSide::Right}) {
    const auto down = hoap1LegChain(side, LegDirection::PelvisToFoot);
    const auto up = hoap1LegChain(side, LegDirection::FootToPelvis);
    auto wd = down.makeWorkspace();
    auto wu = up.makeWorkspace();
    for (int i = 0; i < 6; ++i) {
      CHECK(up.joints()[static_cast<std::size_t>(i)].name ==
            down.joints()[static_cast<std::size_t>(5 - i)].name);
      CHECK(up.lowerLimits()[i] == down.lowerLimits()[5 - i]);
      CHECK(up.upperLimits()[i] == down.upperLimits()[5 - i]);
    }
    for (int trial = 0; trial < 20; ++trial) {
      const Vector<double, 6> q = aegsbfn::test::randomAngles(down, rng);
      const Eigen::Isometry3d foot = down.forwardKinematics(q, wd);
      const Eigen::Isometry3d pelvis = up.forwardKinematics(Vector<double, 6>(q.reverse()), wu);
      CHECK((foot * pelvis).matrix().isIdentity(1e-12));
    }
    // Straight legs: the pelvis is 0.237 m above the sole point and 0.039 m to the side.
    const Eigen::Vector3d p = up.tipPosition(Vector<double, 6>::Zero(), wu);
    CHECK((p - Eigen::Vector3d(0, side == LegSide::Left ? -0.039 : 0.039, 0.237)).norm() < 1e-15);
  }
}

TEST_CASE("HOAP-1 leg limits are the published ranges in radians", "[kinematics][hoap1]") {
  const auto right = hoap1LegChain(LegSide::Right, LegDirection::PelvisToFoot);
  const auto left = hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot);
  const double deg = pi / 180;
  CHECK(right.lowerLimits()[0] == Approx(-90 * deg));
  CHECK(right.upperLimits()[0] == Approx(30 * deg));
  CHECK(left.lowerLimits()[0] == Approx(-30 * deg));
  CHECK(left.upperLimits()[0] == Approx(90 * deg));
  CHECK(right.lowerLimits()[1] == Approx(-30 * deg));
  CHECK(left.upperLimits()[1] == Approx(30 * deg));
  CHECK(right.lowerLimits()[2] == Approx(-115 * deg));
  CHECK(right.upperLimits()[3] == Approx(120 * deg));
  CHECK(left.lowerLimits()[4] == Approx(-60 * deg));
  CHECK(left.upperLimits()[5] == Approx(18 * deg));
  CHECK(right.joints()[3].name == "r_knee");
  CHECK(left.joints()[0].name == "l_hip_yaw");
  Vector<double, 6> q;
  q << 0, 0, 0, 3.0, 0, 0;
  CHECK_FALSE(right.withinLimits(q));
  CHECK(right.clampToLimits(q)[3] == Approx(120 * deg));
  CHECK(right.withinLimits(right.clampToLimits(q)));
}

namespace {

/// A model: base -(fixed)-> a -(rev z)-> b -(fixed)-> c -(rev y)-> d, plus a
/// side branch base -(rev x)-> e.
RobotModel smallModel() {
  RobotModel m;
  m.name = "small";
  for (const char* n : {"base", "a", "b", "c", "d", "e"}) m.links.push_back(Link{n, {}, {}});
  auto joint = [&](const char* name, Joint::Type type, const char* parent, const char* child,
                   Eigen::Vector3d xyz, Eigen::Vector3d rpy, Eigen::Vector3d axis) {
    Joint j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.origin.xyz = xyz;
    j.origin.rpy = rpy;
    j.axis = axis;
    j.limits.lower = -1.0;
    j.limits.upper = 2.0;
    m.joints.push_back(j);
  };
  joint("f1", Joint::Type::Fixed, "base", "a", {0.1, 0, 0}, {0, 0, 0.5}, {1, 0, 0});
  joint("r1", Joint::Type::Revolute, "a", "b", {0, 0.2, 0}, {0.1, 0, 0}, {0, 0, 1});
  joint("f2", Joint::Type::Fixed, "b", "c", {0, 0, -0.3}, {0, 0.2, 0}, {1, 0, 0});
  joint("r2", Joint::Type::Revolute, "c", "d", {0.05, 0, 0}, {0, 0, 0}, {0, 1, 0});
  joint("r3", Joint::Type::Revolute, "base", "e", {0, 0, 0.1}, {0, 0, 0}, {1, 0, 0});
  return m;
}

/// Forward kinematics of base -> d by multiplying the URDF transforms directly.
Eigen::Isometry3d modelPose(const RobotModel& m, double q1, double q2) {
  auto rot = [](const Joint& j, double q) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(q, j.axis.normalized()).toRotationMatrix();
    return t;
  };
  return m.findJoint("f1")->origin.transform() * m.findJoint("r1")->origin.transform() *
         rot(*m.findJoint("r1"), q1) * m.findJoint("f2")->origin.transform() *
         m.findJoint("r2")->origin.transform() * rot(*m.findJoint("r2"), q2);
}

}  // namespace

TEST_CASE("fromModel folds fixed joints into the offsets and matches the model's transforms",
          "[kinematics][chain][model]") {
  const RobotModel m = smallModel();
  Eigen::Isometry3d tipOffset = Eigen::Isometry3d::Identity();
  tipOffset.translation() = Eigen::Vector3d(0, 0, -0.04);
  const auto chain = SerialChain<2>::fromModel(m, "base", "d", tipOffset);
  REQUIRE(chain.joints().size() == 2);
  CHECK(chain.joints()[0].name == "r1");
  CHECK(chain.joints()[1].name == "r2");
  CHECK(chain.lowerLimits()[0] == -1.0);
  CHECK(chain.upperLimits()[1] == 2.0);
  auto ws = chain.makeWorkspace();
  const auto dyn = SerialChain<Dynamic, float>::fromModel(m, "base", "d", tipOffset);
  auto wsd = dyn.makeWorkspace();
  for (double q1 : {-0.7, 0.0, 1.3})
    for (double q2 : {-0.2, 0.9}) {
      const Eigen::Isometry3d expected = modelPose(m, q1, q2) * tipOffset;
      CHECK((chain.forwardKinematics(Eigen::Vector2d(q1, q2), ws).matrix() - expected.matrix())
                .norm() < 1e-14);
      CHECK((dyn.forwardKinematics(Eigen::VectorXf(Eigen::Vector2f(float(q1), float(q2))), wsd)
                 .matrix()
                 .cast<double>() -
             expected.matrix())
                .norm() < 1e-5);
      // Built the other way round, the chain gives the inverse transform.
      const auto up =
          SerialChain<2>::fromModel(m, "d", "base", Eigen::Isometry3d::Identity(), tipOffset);
      auto wu = up.makeWorkspace();
      CHECK(
          (up.forwardKinematics(Eigen::Vector2d(q2, q1), wu).matrix() - expected.inverse().matrix())
              .norm() < 1e-13);
    }
}

TEST_CASE("fromModel reports a bad path or a Dofs mismatch clearly", "[kinematics][chain][model]") {
  const RobotModel m = smallModel();
  REQUIRE_THROWS_WITH(SerialChain<3>::fromModel(m, "base", "d"),
                      "SerialChain<3>::fromModel: expected 3 revolute joints on the path 'base' "
                      "-> 'd', got 2 (r1, r2)");
  REQUIRE_THROWS_WITH(SerialChain<2>::fromModel(m, "base", "nowhere"),
                      "SerialChain<2>::fromModel: model 'small' has no link 'nowhere'");
  REQUIRE_THROWS_WITH(SerialChain<Dynamic>::fromModel(m, "d", "e"),
                      Catch::Contains("links 'd' and 'e' are not on one branch"));
  REQUIRE_THROWS_WITH(SerialChain<Dynamic>::fromModel(m, "base", "a"),
                      Catch::Contains("has no revolute joint"));
  CHECK(SerialChain<1>::fromModel(m, "base", "e").joints()[0].name == "r3");
}

TEST_CASE("SerialChain rejects bad parts with one message naming each", "[kinematics][chain]") {
  using Chain = SerialChain<2>;
  std::vector<Chain::Joint> joints(2);
  joints[0].axis = Eigen::Vector3d::Zero();
  joints[1].lower = 1.0;
  joints[1].upper = -1.0;
  joints[1].name = "elbow";
  Eigen::Isometry3d skewed = Eigen::Isometry3d::Identity();
  skewed.linear()(0, 1) = 0.5;
  REQUIRE_THROWS_WITH(Chain(Eigen::Isometry3d::Identity(), joints, skewed),
                      Catch::StartsWith("SerialChain<2>: ") &&
                          Catch::Contains("tip offset must have a proper rotation") &&
                          Catch::Contains("joint 0 ('') axis must be a finite non-zero vector") &&
                          Catch::Contains("joint 1 ('elbow') limits must satisfy lower <= upper, "
                                          "got [1, -1]"));
  REQUIRE_THROWS_WITH(Chain(Eigen::Isometry3d::Identity(), std::vector<Chain::Joint>(3),
                            Eigen::Isometry3d::Identity()),
                      "SerialChain<2>: expected 2 revolute joints, got 3");
  REQUIRE_THROWS_WITH(
      SerialChain<Dynamic>(Eigen::Isometry3d::Identity(), {}, Eigen::Isometry3d::Identity()),
      "SerialChain: number of joints: expected a positive size, got 0");
  const auto arm = aegsbfn::test::planarArm<Dynamic, double>({1.0, 1.0});
  auto ws = arm.makeWorkspace();
  REQUIRE_THROWS_WITH(arm.forwardKinematics(Eigen::VectorXd::Zero(3), ws),
                      "SerialChain<Dynamic>: expected q and workspace of 2 joints, got q of 3 "
                      "and a workspace of 2");
}
