#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <limits>

#include "aegsbfn/kinematics/position_ik_solver.hpp"
#include "kinematics_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;

namespace {

/// A standing crouch, the starting point of the stamping motion (knee bent).
template <int D, class Scalar>
Vector<Scalar, D> crouch() {
  Vector<Scalar, D> q(6);
  q << Scalar(0), Scalar(0), Scalar(-0.35), Scalar(0.7), Scalar(-0.35), Scalar(0);
  return q;
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("Position IK reaches seeded targets across the HOAP-1 leg workspace",
                        "[kinematics][ik][hoap1]", aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(631));
  PositionIkParams params;
  params.tolerance = std::is_same_v<Scalar, float> ? 1e-4 : 1e-5;
  params.maxIterations = 1000;
  for (LegSide side : {LegSide::Left, LegSide::Right})
    for (LegDirection dir : {LegDirection::PelvisToFoot, LegDirection::FootToPelvis}) {
      const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(side, dir);
      const PositionIkSolver<D, Scalar> solver(leg, params);
      auto ws = leg.makeWorkspace();
      const bool down = dir == LegDirection::PelvisToFoot;
      Vector<Scalar, D> q0 = crouch<D, Scalar>();
      if (!down) q0 = q0.reverse().eval();
      // Region "stamping": hip yaw and hip roll within +-20 deg, the other
      // joints in the middle 90% of their ranges. Region "full": every joint
      // in the middle 90% of its range (includes hip yaw up to ~80 deg).
      for (const bool stamping : {true, false}) {
        const int trials = 200;
        int converged = 0, worst = 0;
        for (int trial = 0; trial < trials; ++trial) {
          Vector<Scalar, D> qTarget = aegsbfn::test::randomAngles(leg, rng, 0.9);
          if (stamping) {
            qTarget[down ? 0 : 5] = Scalar(rng.uniform(-0.35, 0.35));
            qTarget[down ? 1 : 4] = Scalar(rng.uniform(-0.35, 0.35));
          }
          const Eigen::Matrix<Scalar, 3, 1> target = leg.tipPosition(qTarget, ws);
          const auto res = solver.solve(target, q0, ws);
          INFO("side " << int(side) << " dir " << int(dir) << " stamping " << stamping << " trial "
                       << trial << " reason " << toString(res.reason) << " residual "
                       << res.residual << " after " << res.iterations);
          CHECK(leg.withinLimits(res.q));
          CHECK(res.converged == (res.reason == IkStopReason::Converged));
          CHECK(res.converged == (res.residual <= Scalar(params.tolerance)));
          CHECK(res.reason != IkStopReason::Unreachable);
          CHECK(double((leg.tipPosition(res.q, ws) - target).norm()) ==
                Approx(double(res.residual)).margin(1e-6));
          if (res.converged) {
            ++converged;
            worst = std::max(worst, res.iterations);
          }
        }
        std::cout << "HOAP-1 IK side " << int(side) << " dir " << int(dir)
                  << (stamping ? " stamping" : " full") << ": " << converged << "/" << trials
                  << " converged, most iterations " << worst << "\n";
        // From one fixed start a local method ends a few full-range targets
        // in a limit corner; the restarts must reach every one of them.
        CHECK(converged == trials);
      }
    }
}

TEMPLATE_LIST_TEST_CASE("Position IK reports unreachable targets and never leaves the limits",
                        "[kinematics][ik][hoap1]", aegsbfn::test::ChainConfigs<6>) {
  using Scalar = typename TestType::Scalar;
  constexpr int D = TestType::StateDim;
  RandomStream rng(aegsbfn::test::testSeed(632));
  const auto leg = aegsbfn::test::hoap1Leg<D, Scalar>(LegSide::Right, LegDirection::PelvisToFoot);
  const PositionIkSolver<D, Scalar> solver(leg);
  auto ws = leg.makeWorkspace();
  const Vector<Scalar, D> q0 = crouch<D, Scalar>();
  using V3 = Eigen::Matrix<Scalar, 3, 1>;
  const V3 hip(0, Scalar(-0.039), 0);
  // 0.5 m below the hip: twice the leg length.
  auto far = solver.solve(V3(hip + V3(0, 0, Scalar(-0.5))), q0, ws);
  CHECK_FALSE(far.converged);
  CHECK(far.reason == IkStopReason::Unreachable);
  CHECK(far.iterations == 0);
  CHECK(double(far.residual) > 0.2);
  CHECK(leg.withinLimits(far.q));
  // Random targets in a box larger than the leg's reach: whatever the outcome,
  // the joints stay within the limits and the residual is the true one.
  int converged = 0, notConverged = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const V3 target = hip + V3(Scalar(rng.uniform(-0.3, 0.3)), Scalar(rng.uniform(-0.3, 0.3)),
                               Scalar(rng.uniform(-0.3, 0.1)));
    const auto res = solver.solve(target, q0, ws);
    CHECK(leg.withinLimits(res.q));
    CHECK(double((leg.tipPosition(res.q, ws) - target).norm()) ==
          Approx(double(res.residual)).margin(1e-6));
    if ((target - hip).norm() > Scalar(0.2371)) CHECK_FALSE(res.converged);
    CHECK(res.converged == (res.reason == IkStopReason::Converged));
    (res.converged ? converged : notConverged)++;
  }
  CHECK(converged > 0);
  CHECK(notConverged > 0);
}

TEST_CASE("Position IK stalls, within the limits, when the limits block the target",
          "[kinematics][ik]") {
  // A 2-link planar arm whose joints can only move a little: (0, 1.5) is within
  // the reach (2 m) but not within the limits.
  auto arm = aegsbfn::test::planarArm<2, double>({1.0, 1.0});
  std::vector<SerialChain<2>::Joint> joints = arm.joints();
  joints[0].lower = 0.0;
  joints[0].upper = 0.1;
  joints[1].lower = -0.1;
  joints[1].upper = 0.1;
  const SerialChain<2> limited(arm.baseTransform(), joints, arm.tipOffset());
  const PositionIkSolver<2> solver(limited);
  const auto res = solver.solve(Eigen::Vector3d(0.0, 1.5, 0.0), Eigen::Vector2d(0.05, 0.0));
  CHECK_FALSE(res.converged);
  CHECK((res.reason == IkStopReason::Stalled || res.reason == IkStopReason::IterationLimit));
  CHECK(limited.withinLimits(res.q));
  // The best it can do is at the joint-1 upper limit, joint 2 at +0.1 (tip as
  // far toward +y as the limits allow).
  CHECK(res.q[0] == Approx(0.1));
  CHECK(res.q[1] == Approx(0.1).margin(1e-6));
  // And inside the limits it converges.
  auto ws = limited.makeWorkspace();
  const Eigen::Vector3d reachable = limited.tipPosition(Eigen::Vector2d(0.02, 0.08), ws);
  const auto ok = solver.solve(reachable, Eigen::Vector2d(0.05, 0.03));
  CHECK(ok.converged);
  CHECK(ok.residual <= 1e-5);
}

TEST_CASE("Position IK stops at the iteration cap and says so", "[kinematics][ik]") {
  PositionIkParams params;
  params.maxIterations = 2;
  params.maxTaskStep = 0.001;
  const PositionIkSolver<6> solver(hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot),
                                   params);
  Vector<double, 6> q0 = Vector<double, 6>::Zero();
  q0[3] = 0.5;
  // maxIterations caps each attempt; the result counts the steps of all
  // attempts (the first plus params.restarts more).
  params.restarts = 0;
  const PositionIkSolver<6> single(hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot),
                                   params);
  const auto res = single.solve(Eigen::Vector3d(0.03, 0.039, -0.2), q0);
  CHECK_FALSE(res.converged);
  CHECK(res.reason == IkStopReason::IterationLimit);
  CHECK(res.iterations == 2);
  CHECK(toString(res.reason) == "IterationLimit");
  const auto withRestarts = solver.solve(Eigen::Vector3d(0.03, 0.039, -0.2), q0);
  CHECK_FALSE(withRestarts.converged);
  CHECK(withRestarts.reason == IkStopReason::IterationLimit);
  CHECK(withRestarts.iterations == 2 * (1 + PositionIkParams{}.restarts));
}

TEST_CASE("Position IK reports the manipulability at q0 when q0 already meets the target",
          "[kinematics][ik]") {
  const auto leg = hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot);
  const PositionIkSolver<6> solver(leg, PositionIkParams{});
  Vector<double, 6> q0;
  q0 << 0.0, 0.05, -0.35, 0.7, -0.35, -0.05;
  auto ws = leg.makeWorkspace();
  const Eigen::Vector3d target = leg.tipPosition(q0, ws);
  const auto res = solver.solve(target, q0, ws);
  CHECK(res.converged);
  CHECK(res.iterations == 0);
  leg.computeJacobian(q0, ws);
  const Eigen::Matrix<double, 3, 6> j = ws.jacobian().topRows<3>();
  // w = sqrt(det(J J^T)) of eq. 19, by hand.
  CHECK(res.manipulability == Approx(std::sqrt((j * j.transpose()).determinant())).epsilon(1e-12));
  CHECK(res.manipulability > 0.0);
}

TEST_CASE("Position IK parameters and inputs are validated", "[kinematics][ik]") {
  PositionIkParams bad;
  bad.maxIterations = 0;
  bad.tolerance = -1;
  bad.maxJointStep = std::numeric_limits<double>::quiet_NaN();
  bad.inverse.k0 = -0.5;
  const auto leg = hoap1LegChain(LegSide::Left, LegDirection::PelvisToFoot);
  REQUIRE_THROWS_WITH(PositionIkSolver<6>(leg, bad),
                      Catch::StartsWith("PositionIkParams: ") &&
                          Catch::Contains("maxIterations must be >= 1, got 0") &&
                          Catch::Contains("tolerance must be finite and > 0, got -1") &&
                          Catch::Contains("maxJointStep must be finite and > 0, got nan") &&
                          Catch::Contains("inverse.k0 must be finite and >= 0, got -0.5"));
  const PositionIkSolver<6> solver(leg);
  REQUIRE_THROWS_WITH(solver.solve(Eigen::Vector3d(std::nan(""), 0, 0), Vector<double, 6>::Zero()),
                      "PositionIkSolver::solve: target and q0 must be finite");
  const PositionIkSolver<Dynamic> dyn(aegsbfn::test::asChain<Dynamic, double>(leg));
  REQUIRE_THROWS_WITH(dyn.solve(Eigen::Vector3d::Zero(), Eigen::VectorXd::Zero(5)),
                      "PositionIkSolver::solve: expected a target of 3 and q0 of 6 entries, got 3 "
                      "and 5");
}
