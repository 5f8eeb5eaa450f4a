// bench_network.cpp - cost of one GaussianSoftmaxNetwork::evaluate (eqs. 8-9
// and the output W^T b) for N units, StateDim 8 (stand-up) and 20 (stamping),
// fixed vs Dynamic state dimension, float and double. OutDim is 3 (the
// stand-up actor). Results and the command line: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/network/gaussian_softmax_network.hpp"

namespace {

constexpr int kOutDim = 3;

/// The experiments' diagonal of M: (1.0, 0.57) repeated for the stand-up
/// state, (2.0, 1.1) repeated for the stamping state.
template <class Scalar>
aegsbfn::VectorX<Scalar> shapeDiagonal(aegsbfn::Index dim) {
  aegsbfn::VectorX<Scalar> m(dim);
  for (aegsbfn::Index k = 0; k < dim; ++k)
    m(k) = dim == 8 ? (k % 2 == 0 ? Scalar(1.0) : Scalar(0.57))
                    : (k % 2 == 0 ? Scalar(2.0) : Scalar(1.1));
  return m;
}

template <int StateDimT, class Scalar>
void bmEvaluate(benchmark::State& bm, aegsbfn::Index dim) {
  using Net = aegsbfn::GaussianSoftmaxNetwork<StateDimT, kOutDim, Scalar>;
  const aegsbfn::Index units = bm.range(0);
  aegsbfn::RandomStream rng(20070101);
  typename Net::Params params;
  params.initialCapacity = units;
  Net net(Net::Shape::diagonal(shapeDiagonal<Scalar>(dim)), kOutDim, params);
  aegsbfn::VectorX<Scalar> c(dim);
  for (aegsbfn::Index i = 0; i < units; ++i) {
    for (aegsbfn::Index k = 0; k < dim; ++k) c(k) = Scalar(rng.uniform(-2.0, 2.0));
    const auto index = net.addUnit(c);
    for (int j = 0; j < kOutDim; ++j) net.weights (*index)(j) = Scalar(rng.uniform(-1.0, 1.0));
  }
  std::vector<typename Net::StateVector> states;
  for (int s = 0; s < 64; ++s) {
    typename Net::StateVector x(dim);
    for (aegsbfn::Index k = 0; k < dim; ++k) x(k) = Scalar(rng.uniform(-2.0, 2.0));
    states.push_back(x);
  }
  auto ws = net.makeWorkspace();
  std::size_t next = 0;
  for (auto _ : bm) {
    net.evaluate(states[next], ws);
    benchmark::DoNotOptimize(ws.output().data());
    benchmark::ClobberMemory();
    next = (next + 1) & 63;
  }
  bm.SetItemsProcessed(bm.iterations());
  // ns per unit-dimension = 1e9 / (rate * N * StateDim); reported as a counter.
  bm.counters["unitDims"] = double(units * dim);
  bm.counters["nsPerUnitDim"] =
      benchmark::Counter(double(units * dim), benchmark::Counter::kIsIterationInvariantRate |
                                                  benchmark::Counter::kInvert);
}

template <int StateDimT, class Scalar>
void bmFixed(benchmark::State& bm) {
  bmEvaluate<StateDimT, Scalar>(bm, StateDimT);
}
template <int RuntimeDim, class Scalar>
void bmDynamic(benchmark::State& bm) {
  bmEvaluate<aegsbfn::Dynamic, Scalar>(bm, RuntimeDim);
}

/// The part of evaluate that does not depend on StateDim at all: from the
/// log-activations on (the shifted exponentials and their sum, a = e exp(shift),
/// b = e / sum, the output W^T b), with evaluate's own kernel and Eigen
/// expressions. Whatever fixed sizes save, they save it on the rest, so
/// T(evaluate, Dynamic) / T(this) bounds the fixed-vs-Dynamic speed-up
/// (docs/benchmarks.md, "Network").
template <class Scalar>
void bmStateDimFreePart(benchmark::State& bm) {
  const aegsbfn::Index units = bm.range(0);
  aegsbfn::RandomStream rng(20070101);
  aegsbfn::VectorX<Scalar> logA(units), e(units), a(units);
  Eigen::Matrix<Scalar, Eigen::Dynamic, kOutDim> w(units, kOutDim);  // as the network's
  Eigen::Matrix<Scalar, kOutDim, 1> out;
  for (aegsbfn::Index i = 0; i < units; ++i) {
    logA(i) = Scalar(-rng.uniform(0.0, 20.0));
    for (int j = 0; j < kOutDim; ++j) w(i, j) = Scalar(rng.uniform(-1.0, 1.0));
  }
  const Scalar shift = logA.maxCoeff();
  for (auto _ : bm) {
    benchmark::DoNotOptimize(logA.data());
    const Scalar sum = aegsbfn::detail::shiftedExpSum(logA.data(), shift, e.data(), units);
    a = e * aegsbfn::detail::expNonPositive(shift);
    e *= Scalar(1) / sum;
    out.noalias() = w.transpose() * e;
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  bm.SetItemsProcessed(bm.iterations());
}

#define AEGSBFN_UNITS ->Arg(8)->Arg(72)->Arg(512)->Arg(4096)
BENCHMARK_TEMPLATE(bmFixed, 8, double) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmDynamic, 8, double) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmFixed, 8, float) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmDynamic, 8, float) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmFixed, 20, double) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmDynamic, 20, double) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmFixed, 20, float) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmDynamic, 20, float) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmStateDimFreePart, double) AEGSBFN_UNITS;
BENCHMARK_TEMPLATE(bmStateDimFreePart, float) AEGSBFN_UNITS;

}  // namespace

BENCHMARK_MAIN();
