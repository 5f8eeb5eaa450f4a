#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include <Eigen/SVD>

#include "aegsbfn/kinematics/singularity_robust_inverse.hpp"
#include "kinematics_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;

namespace {

/// The reference step J^T (J J^T + k I)^-1 dP from a JacobiSVD of J
/// (J = U S V^T gives V diag(s / (s^2 + k)) U^T dP), in double.
Eigen::VectorXd svdStep(const Eigen::MatrixXd& j, const Eigen::VectorXd& dP, double k) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  Eigen::VectorXd gain(s.size());
  for (Index i = 0; i < s.size(); ++i)
    gain[i] = (s[i] * s[i] + k) > 0 ? s[i] / (s[i] * s[i] + k) : 0;
  return svd.matrixV() * gain.asDiagonal() * (svd.matrixU().transpose() * dP);
}

/// w as the product of the singular values (independent of the determinant).
double svdManipulability(const Eigen::MatrixXd& j) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(j);
  return svd.singularValues().prod();
}

template <class Scalar>
double stepTol() {
  return std::is_same_v<Scalar, float> ? 2e-3 : 1e-9;
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("SR step equals the Moore-Penrose step when w >= w0", "[kinematics][sr]",
                        aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(621));
  const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(LegSide::Left, LegDirection::PelvisToFoot);
  auto ws = leg.makeWorkspace();
  // The leg's w (m^3) mostly lies below the paper's w0 = 0.003 (docs/kinematics.md), so a
  // smaller w0 leaves most configurations undamped here.
  SingularityRobustParams params;
  params.w0 = 2e-4;
  const SingularityRobustInverse<3, D, Scalar> sr(params);
  int tested = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector<Scalar, D> q = aegsbfn::test::randomAngles(leg, rng);
    leg.computeJacobian(q, ws);
    const Matrix<Scalar, 3, D> j = ws.jacobian().template topRows<3>();
    const Eigen::Vector3d dP(rng.normal(0, 0.01), rng.normal(0, 0.01), rng.normal(0, 0.01));
    const auto step = sr.step(j, dP.cast<Scalar>());
    const Eigen::MatrixXd jd = j.template cast<double>();
    const double w = svdManipulability(jd);
    CHECK(double(step.manipulability) ==
          Approx(w).epsilon(std::is_same_v<Scalar, float> ? 1e-3 : 1e-9));
    if (w < params.w0 * 1.01) continue;  // damped region: tested below
    ++tested;
    CHECK(step.damping == Scalar(0));
    const Eigen::VectorXd pinv = jd.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(dP);
    const Eigen::VectorXd got = step.dtheta.template cast<double>();
    INFO("trial " << trial << " w " << w);
    CHECK((got - pinv).norm() <= stepTol<Scalar>() * pinv.norm());
    // It solves the task exactly.
    CHECK((jd * got - dP).norm() <= stepTol<Scalar>() * dP.norm());
  }
  CHECK(tested > 20);
}

TEMPLATE_LIST_TEST_CASE("SR step equals J^T (J J^T + k I)^-1 dP from a JacobiSVD when w < w0",
                        "[kinematics][sr]", aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(622));
  const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(LegSide::Right, LegDirection::FootToPelvis);
  auto ws = leg.makeWorkspace();
  SingularityRobustParams params;
  params.k0 = 0.02;
  params.w0 = 0.02;  // above every w of the leg: the damping always acts
  const SingularityRobustInverse<3, D, Scalar> sr(params);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector<Scalar, D> q = aegsbfn::test::randomAngles(leg, rng);
    leg.computeJacobian(q, ws);
    const Matrix<Scalar, 3, D> j = ws.jacobian().template topRows<3>();
    const Eigen::Vector3d dP(rng.normal(0, 0.01), rng.normal(0, 0.01), rng.normal(0, 0.01));
    const auto step = sr.step(j, dP.cast<Scalar>());
    const Eigen::MatrixXd jd = j.template cast<double>();
    const double w = svdManipulability(jd);
    REQUIRE(w < params.w0);
    const double k = params.k0 * (1 - w / params.w0) * (1 - w / params.w0);
    CHECK(double(step.damping) == Approx(k).epsilon(std::is_same_v<Scalar, float> ? 1e-4 : 1e-12));
    const Eigen::VectorXd expected = svdStep(jd, dP, k);
    INFO("trial " << trial << " w " << w << " k " << k);
    CHECK((step.dtheta.template cast<double>() - expected).norm() <=
          stepTol<Scalar>() * expected.norm());
  }
}

TEST_CASE("SR step on a wide random Jacobian (Dynamic sizes) matches the SVD reference",
          "[kinematics][sr]") {
  RandomStream rng(aegsbfn::test::testSeed(623));
  const SingularityRobustInverse<Dynamic, Dynamic> sr({0.05, 0.5});
  for (int trial = 0; trial < 50; ++trial) {
    const Index m = 1 + Index(rng.below(4)), n = m + Index(rng.below(4));
    Eigen::MatrixXd j(m, n);
    for (Index r = 0; r < m; ++r)
      for (Index c = 0; c < n; ++c) j(r, c) = rng.normal(0, 0.5);
    Eigen::VectorXd dP(m);
    for (Index r = 0; r < m; ++r) dP[r] = rng.normal();
    const auto step = sr.step(j, dP);
    const double w = svdManipulability(j);
    const double k = w < 0.5 ? 0.05 * (1 - w / 0.5) * (1 - w / 0.5) : 0.0;
    CHECK(step.manipulability == Approx(w).epsilon(1e-10));
    CHECK(step.damping == Approx(k).margin(1e-15));
    const Eigen::VectorXd expected = svdStep(j, dP, k);
    CHECK((step.dtheta - expected).norm() <= 1e-9 * expected.norm());
  }
}

TEST_CASE("SR step stays bounded and continuous as a HOAP-1 leg straightens (w -> 0)",
          "[kinematics][sr][hoap1]") {
  const auto leg = hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot);
  auto ws = leg.makeWorkspace();
  const SingularityRobustInverse<3, 6> sr;
  const Eigen::Vector3d dP(0.003, -0.002, 0.005);  // includes a component along the leg
  auto stepAt = [&](double bend) {
    Vector<double, 6> q;
    q << 0.05, 0.02, -bend, 2 * bend, -bend, 0.0;
    leg.computeJacobian(q, ws);
    const Eigen::Matrix<double, 3, 6> j = ws.jacobian().topRows<3>();
    return std::make_pair(sr.step(j, dP), Eigen::MatrixXd(j));
  };
  const auto [straight, jStraight] = stepAt(0.0);
  CHECK(straight.manipulability < 1e-8);  // 0 up to rounding (sqrt of a rounded 0)
  CHECK(straight.damping == Approx(0.01).epsilon(1e-6));
  CHECK(straight.dtheta.allFinite());
  double previousDistance = std::numeric_limits<double>::infinity();
  for (double bend = 0.3; bend > 1e-9; bend *= 0.5) {
    const auto [s, j] = stepAt(bend);
    INFO("knee bend " << 2 * bend << " w " << s.manipulability << " k_s " << s.damping);
    // |J^T (J J^T + k)^-1 dP| <= |dP| max_s s / (s^2 + k) <= |dP| / (2 sqrt(k)).
    if (s.damping > 0)
      CHECK(s.dtheta.norm() <= dP.norm() / (2 * std::sqrt(s.damping)) * (1 + 1e-9));
    // The step approaches the straight-leg step ...
    const double distance = (s.dtheta - straight.dtheta).norm();
    if (bend < 0.01) {
      CHECK(distance <= previousDistance * (1 + 1e-9));
      CHECK(distance <= 50 * bend);
    }
    previousDistance = distance;
    // ... while the undamped pseudo-inverse step blows up.
    if (bend < 1e-4) {
      const Eigen::VectorXd pinv = j.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(dP);
      CHECK(pinv.norm() > 100 * s.dtheta.norm());
    }
  }
}

TEST_CASE("SR damping is continuous where w crosses w0", "[kinematics][sr]") {
  const SingularityRobustInverse<2, 2> sr;
  // J = diag(a, b) has w = a b; sweep w through w0 = 0.003.
  Eigen::Vector2d dP(0.01, 0.02);
  Eigen::Vector2d previous = Eigen::Vector2d::Zero();
  bool first = true;
  for (double w = 0.0025; w <= 0.0035; w += 1e-6) {
    Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
    j(0, 0) = 0.05;
    j(1, 1) = w / 0.05;
    const auto s = sr.step(j, dP);
    CHECK(s.damping == Approx(w < 0.003 ? 0.01 * std::pow(1 - w / 0.003, 2) : 0.0).margin(1e-15));
    if (!first) CHECK((s.dtheta - previous).norm() < 1e-3);  // w moved by 1e-6
    previous = s.dtheta;
    first = false;
  }
  CHECK(sr.damping(0.003) == 0.0);
  CHECK(sr.damping(0.0) == Approx(0.01));
  CHECK(sr.damping(0.0015) == Approx(0.0025));
}

TEST_CASE("SR manipulability clamps a rounded negative determinant at 0", "[kinematics][sr]") {
  // Rank-1 3x3 Gram matrix: det is 0 in exact arithmetic and may round either way.
  Eigen::Matrix<double, 3, 4> j;
  j.row(0) << 0.1, 0.2, 0.3, 0.4;
  j.row(1) = 3.0 * j.row(0);
  j.row(2) = -7.0 * j.row(0);
  const double w = SingularityRobustInverse<3, 4>::manipulability(j);
  CHECK(std::isfinite(w));
  CHECK(w >= 0.0);
  CHECK(w < 1e-6);
  const auto s = SingularityRobustInverse<3, 4>().step(j, Eigen::Vector3d(0.01, 0.0, 0.0));
  CHECK(s.dtheta.allFinite());
  CHECK(s.damping == Approx(0.01).epsilon(1e-3));
}

TEST_CASE("SR parameters are validated with one message", "[kinematics][sr]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_WITH(
      (SingularityRobustInverse<3, 6>({-0.1, 0.003})),
      "SingularityRobustParams: k0 must be finite and >= 0, got -0.10000000000000001");
  REQUIRE_THROWS_WITH((SingularityRobustInverse<3, 6>({0.01, 0.0})),
                      "SingularityRobustParams: w0 must be finite and > 0, got 0");
  REQUIRE_THROWS_WITH((SingularityRobustInverse<3, 6>({nan, nan})),
                      Catch::Contains("k0 must be finite and >= 0, got nan") &&
                          Catch::Contains("; w0 must be finite and > 0, got nan"));
  REQUIRE_THROWS_AS((SingularityRobustInverse<3, 6>({0.01, -1.0})), std::invalid_argument);
  REQUIRE_NOTHROW((SingularityRobustInverse<3, 6>({0.0, 0.003})));
  const SingularityRobustInverse<Dynamic, Dynamic> sr;
  REQUIRE_THROWS_WITH(sr.step(Eigen::MatrixXd::Zero(3, 6), Eigen::VectorXd::Zero(2)),
                      "SingularityRobustInverse::step: expected J of any x any and dP of "
                      "J.rows() entries, got J of 3 x 6 and dP of 2");
  const SingularityRobustInverse<3, 6> fixed;
  REQUIRE_THROWS_WITH(fixed.step(Eigen::MatrixXd::Zero(3, 5), Eigen::VectorXd::Zero(3)),
                      Catch::Contains("expected J of 3 x 6"));
}

TEST_CASE("Manipulability over the HOAP-1 leg workspace (survey printed for the docs)",
          "[kinematics][sr][hoap1]") {
  RandomStream rng(aegsbfn::test::testSeed(624));
  const auto leg = hoap1LegChain(LegSide::Right, LegDirection::PelvisToFoot);
  const auto up = hoap1LegChain(LegSide::Right, LegDirection::FootToPelvis);
  auto ws = leg.makeWorkspace();
  auto wsu = up.makeWorkspace();
  std::vector<double> ws3;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Vector<double, 6> q = aegsbfn::test::randomAngles(leg, rng);
    leg.computeJacobian(q, ws);
    const Eigen::Matrix<double, 3, 6> j = ws.jacobian().topRows<3>();
    const double w = SingularityRobustInverse<3, 6>::manipulability(j);
    // Hadamard: det(J J^T) <= product of the squared row norms.
    CHECK(w <= std::sqrt(j.row(0).squaredNorm() * j.row(1).squaredNorm() * j.row(2).squaredNorm()) *
                   (1 + 1e-12));
    CHECK(w == Approx(svdManipulability(j)).epsilon(1e-9).margin(1e-15));
    // The foot -> pelvis chain at the same posture: its linear Jacobian is the
    // pelvis-to-foot one seen from the moving foot, so w agrees up to the
    // offset of the reference point; just record that it is finite here.
    up.computeJacobian(Vector<double, 6>(q.reverse()), wsu);
    CHECK(std::isfinite(SingularityRobustInverse<3, 6>::manipulability(
        Eigen::Matrix<double, 3, 6>(wsu.jacobian().topRows<3>()))));
    ws3.push_back(w);
  }
  std::sort(ws3.begin(), ws3.end());
  auto pct = [&](double p) { return ws3[static_cast<std::size_t>(p * (n - 1))]; };
  const double below = double(std::lower_bound(ws3.begin(), ws3.end(), 0.003) - ws3.begin()) / n;
  std::cout << "HOAP-1 right leg, pelvis->sole, 3-D position task, " << n
            << " uniform postures within the limits: w (m^3) min " << pct(0) << ", 5% " << pct(0.05)
            << ", median " << pct(0.5) << ", 95% " << pct(0.95) << ", max " << pct(1.0)
            << "; fraction with w < 0.003: " << below << "\n";
  Vector<double, 6> straight = Vector<double, 6>::Zero();
  leg.computeJacobian(straight, ws);
  CHECK(SingularityRobustInverse<3, 6>::manipulability(
            Eigen::Matrix<double, 3, 6>(ws.jacobian().topRows<3>())) < 1e-8);
  CHECK(pct(1.0) > pct(0.5));
}
