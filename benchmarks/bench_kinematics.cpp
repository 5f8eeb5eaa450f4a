// Kinematics microbenchmarks: one singularity-robust step (eq. 18-19) for a
// 6-joint HOAP-1 leg with a 3-D position task, forward kinematics, the
// Jacobian, and a full position solve. Results: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/kinematics.hpp"

using namespace aegsbfn;

namespace {

/// 64 postures inside the limits, so the timings do not depend on one pose.
template <int Dofs, class Scalar>
std::vector<Vector<Scalar, Dofs>> postures(const SerialChain<Dofs, Scalar>& leg) {
  RandomStream rng(2007);
  std::vector<Vector<Scalar, Dofs>> qs;
  for (int k = 0; k < 64; ++k) {
    Vector<Scalar, Dofs> q(leg.dofs());
    for (Index i = 0; i < leg.dofs(); ++i)
      q[i] = static_cast<Scalar>(
          rng.uniform(double(leg.lowerLimits()[i]) * 0.9, double(leg.upperLimits()[i]) * 0.9));
    qs.push_back(q);
  }
  return qs;
}

template <int Dofs, class Scalar>
SerialChain<Dofs, Scalar> leg() {
  const auto fixed = hoap1LegChain<Scalar>(LegSide::Right, LegDirection::PelvisToFoot);
  return SerialChain<Dofs, Scalar>(fixed.baseTransform(), fixed.joints(), fixed.tipOffset());
}

template <int Dofs, class Scalar>
void BM_ForwardKinematics(benchmark::State& state) {
  const auto chain = leg<Dofs, Scalar>();
  auto ws = chain.makeWorkspace();
  const auto qs = postures(chain);
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(chain.forwardKinematics(qs[k++ & 63], ws).matrix().data());
    benchmark::ClobberMemory();
  }
}

template <int Dofs, class Scalar>
void BM_Jacobian(benchmark::State& state) {
  const auto chain = leg<Dofs, Scalar>();
  auto ws = chain.makeWorkspace();
  const auto qs = postures(chain);
  const JacobianRows rows = state.range(0) == 3 ? JacobianRows::Linear : JacobianRows::Full;
  std::size_t k = 0;
  for (auto _ : state) {
    chain.computeJacobian(qs[k++ & 63], ws, rows);
    benchmark::DoNotOptimize(ws.jacobian().data());
    benchmark::ClobberMemory();
  }
}

/// The SR step alone, on precomputed Jacobians.
template <int Dofs, class Scalar>
void BM_SrStep(benchmark::State& state) {
  const auto chain = leg<Dofs, Scalar>();
  auto ws = chain.makeWorkspace();
  std::vector<Matrix<Scalar, 3, Dofs>> js;
  for (const auto& q : postures(chain)) {
    chain.computeJacobian(q, ws);
    js.push_back(ws.jacobian().template topRows<3>());
  }
  const SingularityRobustInverse<3, Dofs, Scalar> sr;
  const Eigen::Matrix<Scalar, 3, 1> dP(Scalar(0.001), Scalar(-0.002), Scalar(0.0015));
  std::size_t k = 0;
  for (auto _ : state) {
    const auto step = sr.step(js[k++ & 63], dP);
    benchmark::DoNotOptimize(step.dtheta.data());
    benchmark::DoNotOptimize(step.damping);
  }
}

/// One full IK iteration's kinematics: Jacobian (with FK) plus the SR step.
template <int Dofs, class Scalar>
void BM_JacobianAndSrStep(benchmark::State& state) {
  const auto chain = leg<Dofs, Scalar>();
  auto ws = chain.makeWorkspace();
  const auto qs = postures(chain);
  const SingularityRobustInverse<3, Dofs, Scalar> sr;
  const Eigen::Matrix<Scalar, 3, 1> dP(Scalar(0.001), Scalar(-0.002), Scalar(0.0015));
  std::size_t k = 0;
  for (auto _ : state) {
    chain.computeJacobian(qs[k++ & 63], ws);
    const auto step = sr.step(ws.jacobian().template topRows<3>(), dP);
    benchmark::DoNotOptimize(step.dtheta.data());
  }
}

/// A full solve from the standing crouch to targets from random postures
/// (tolerance 1e-5 m); reports the mean iterations.
template <int Dofs, class Scalar>
void BM_PositionSolve(benchmark::State& state) {
  const auto chain = leg<Dofs, Scalar>();
  auto ws = chain.makeWorkspace();
  std::vector<Eigen::Matrix<Scalar, 3, 1>> targets;
  for (const auto& q : postures(chain)) targets.push_back(chain.tipPosition(q, ws));
  const PositionIkSolver<Dofs, Scalar> solver(chain);
  Vector<Scalar, Dofs> q0(6);
  q0 << 0, 0, Scalar(-0.35), Scalar(0.7), Scalar(-0.35), 0;
  std::size_t k = 0;
  double iterations = 0;
  for (auto _ : state) {
    const auto res = solver.solve(targets[k++ & 63], q0, ws);
    iterations += res.iterations;
    benchmark::DoNotOptimize(res.q.data());
  }
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_SrStep, 6, double);
BENCHMARK_TEMPLATE(BM_SrStep, 6, float);
BENCHMARK_TEMPLATE(BM_SrStep, Dynamic, double);
BENCHMARK_TEMPLATE(BM_ForwardKinematics, 6, double);
BENCHMARK_TEMPLATE(BM_ForwardKinematics, Dynamic, double);
BENCHMARK_TEMPLATE(BM_Jacobian, 6, double)->Arg(3)->Arg(6);
BENCHMARK_TEMPLATE(BM_Jacobian, Dynamic, double)->Arg(3);
BENCHMARK_TEMPLATE(BM_JacobianAndSrStep, 6, double);
BENCHMARK_TEMPLATE(BM_PositionSolve, 6, double);

BENCHMARK_MAIN();
