// bench_learning.cpp - one learner step (act + learn) of the actor-critic at
// the stand-up experiment's size: StateDim 8, ActionDim 3, 72 units per
// network (the unit count the paper reports at trial 2922), double.
// States and rewards are precomputed, so only the learner is timed.
#include <benchmark/benchmark.h>

#include <vector>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"

using namespace aegsbfn;

namespace {

constexpr int kUnits = 72;
constexpr int kStates = 4096;

template <class Agent>
void stepLoop(benchmark::State& bench, Agent& agent) {
  RandomStream rng(7, 1);
  std::vector<Vector<double, 8>> states(kStates);
  std::vector<double> rewards(kStates);
  for (int k = 0; k < kStates; ++k) {
    for (int i = 0; i < 8; ++i) states[k](i) = rng.uniform(-1.0, 1.0);
    rewards[k] = rng.uniform(-1.0, 0.0);
  }
  for (int i = 0; i < kUnits; ++i) {
    agent.actorNetwork().addUnit(states[i]);
    agent.criticNetwork().addUnit(states[i]);
  }
  int k = 0;
  agent.beginTrial(states[0]);
  for (auto _ : bench) {
    const int next = (k + 1) % kStates;
    benchmark::DoNotOptimize(agent.act(states[k]).data());
    const auto r = agent.learn(rewards[k], states[next], false, false);
    benchmark::DoNotOptimize(r.delta);
    k = next;
  }
  bench.SetItemsProcessed(bench.iterations());
  bench.counters["actor_units"] = double(agent.actorNetwork().units());
  bench.counters["critic_units"] = double(agent.criticNetwork().units());
}

const Eigen::VectorXd paperShape =
    (Eigen::VectorXd(8) << 1.0, 0.57, 1.0, 0.57, 1.0, 0.57, 1.0, 0.57).finished();

void BM_ActLearn_NoGrowth(benchmark::State& bench) {
  using Agent = ActorCritic<8, 3, NoGrowth, NoGrowth, WhiteGaussianNoise>;
  const auto shape = ShapeMatrix<8>::diagonal(paperShape);
  Agent agent(ActorCriticParams{}, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), {},
              {}, {}, RandomStream(1));
  stepLoop(bench, agent);
}

// AE-GSBFN bookkeeping runs every step (xi update, elimination scan,
// allocation test); thresholds keep the unit set at 72 so steps compare.
void BM_ActLearn_AeGsbfn(benchmark::State& bench) {
  using Agent = ActorCritic<8, 3, AeGsbfnGrowth, AeGsbfnGrowth, LowPassNoise>;
  const auto shape = ShapeMatrix<8>::diagonal(paperShape);
  AeGsbfnGrowth::Params gp;
  gp.allocation.aMin = 1e-300;  // never "far from every unit"
  gp.xiMax = 1e300;             // never eliminated
  Agent agent(ActorCriticParams{}, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), gp,
              gp, {}, RandomStream(1));
  stepLoop(bench, agent);
}

}  // namespace

BENCHMARK(BM_ActLearn_NoGrowth);
BENCHMARK(BM_ActLearn_AeGsbfn);
BENCHMARK_MAIN();
