// Proves that forward kinematics, the Jacobian, one singularity-robust step
// and a position solve allocate no heap memory with fixed dimensions.
// EIGEN_RUNTIME_NO_MALLOC makes every Eigen allocation check a flag; the
// check goes through eigen_assert, which Release builds (NDEBUG) compile out,
// so this file supplies its own eigen_assert that counts failures. Both
// change Eigen's inline functions, so this file is its own executable.
#define EIGEN_RUNTIME_NO_MALLOC
namespace nomalloc {
inline int violations = 0;
inline const char* lastViolation = "";
}  // namespace nomalloc
#define eigen_assert(x)       \
  ((x) ? static_cast<void>(0) \
       : static_cast<void>((++::nomalloc::violations, ::nomalloc::lastViolation = #x)))
#include <Eigen/Core>

#include <catch2/catch.hpp>

#include "aegsbfn/kinematics/hoap1_legs.hpp"
#include "aegsbfn/kinematics/position_ik_solver.hpp"
#include "aegsbfn/kinematics/serial_chain.hpp"
#include "aegsbfn/kinematics/singularity_robust_inverse.hpp"

using namespace aegsbfn;

namespace {

/// Forbids Eigen heap allocation for its lifetime.
struct NoMalloc {
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  NoMalloc(const NoMalloc&) = delete;
  NoMalloc& operator=(const NoMalloc&) = delete;
};

}  // namespace

TEMPLATE_TEST_CASE("Fixed-size FK, Jacobian and SR step allocate nothing", "[kinematics][nomalloc]",
                   float, double) {
  using Scalar = TestType;
  const auto leg = hoap1LegChain<Scalar>(LegSide::Right, LegDirection::PelvisToFoot);
  auto ws = leg.makeWorkspace();
  const SingularityRobustInverse<3, 6, Scalar> sr;
  Vector<Scalar, 6> q;
  q << Scalar(0.1), Scalar(-0.05), Scalar(-0.4), Scalar(0.8), Scalar(-0.4), Scalar(0.05);
  const Eigen::Matrix<Scalar, 3, 1> dP(Scalar(0.001), Scalar(-0.002), Scalar(0.003));
  Scalar sink = 0;
  {
    const NoMalloc guard;
    sink += leg.forwardKinematics(q, ws).translation().sum();
    leg.computeJacobian(q, ws, JacobianRows::Full);
    sink += ws.jacobian().sum();
    const typename SingularityRobustInverse<3, 6, Scalar>::Step step =
        sr.step(ws.jacobian().template topRows<3>(), dP);
    sink += step.dtheta.sum() + step.manipulability + step.damping;
    const Matrix<Scalar, 3, 6> j = leg.positionJacobian(q, ws);
    sink += j.sum();
    q = leg.clampToLimits(q + step.dtheta);
  }
  CHECK(std::isfinite(sink));
  INFO(nomalloc::lastViolation);
  CHECK(nomalloc::violations == 0);
  CHECK(Eigen::internal::is_malloc_allowed());
}

TEST_CASE("A fixed-size position solve with a workspace allocates nothing",
          "[kinematics][nomalloc]") {
  const PositionIkSolver<6> solver(hoap1LegChain(LegSide::Left, LegDirection::FootToPelvis));
  auto ws = solver.chain().makeWorkspace();
  Vector<double, 6> q0;
  q0 << 0, -0.35, 0.7, -0.35, 0, 0;
  const Eigen::Vector3d target(0.01, -0.03, 0.21);
  PositionIkResult<6> res;
  {
    const NoMalloc guard;
    res = solver.solve(target, q0, ws);
  }
  CHECK(res.converged);
  INFO(nomalloc::lastViolation);
  CHECK(nomalloc::violations == 0);
}

TEST_CASE("The no-malloc guard does catch a dynamic allocation", "[kinematics][nomalloc]") {
  const int before = nomalloc::violations;
  {
    const NoMalloc guard;
    Eigen::VectorXd v(64);
    v.setZero();
  }
  CHECK(nomalloc::violations > before);
  nomalloc::violations = before;
}
