// train(): callbacks, statistics, stopping, determinism (reliability rule
// L6), resume equivalence, and a short seeded learning run that must beat
// an untrained learner by a wide margin.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <utility>
#include <vector>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/evaluate.hpp"
#include "aegsbfn/learning/train.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "learning_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::bitIdentical;
using aegsbfn::test::WallTask;

namespace {

template <class Scalar = double>
using Agent2 = ActorCritic<2, 1, AeGsbfnGrowth, AeGsbfnGrowth, WhiteGaussianNoise, Scalar>;

/// The learner configuration used on the 2-D tasks: the paper's rates and
/// discount, dt matched to the task, M = 2 I, sigma = 0.5.
template <class Scalar = double>
Agent2<Scalar> makeAgent(std::uint64_t seed, double alpha = 0.1, double beta = 0.02) {
  ActorCriticParams p;
  p.dt = 0.05;
  p.actor.uMax = {2.0};
  p.actor.alpha = alpha;
  p.critic.beta = beta;
  AeGsbfnGrowth::Params gp;
  gp.allocation.deltaMax = 0.1;
  gp.allocation.aMin = 0.5;
  auto shape = ShapeMatrix<2, Scalar>::uniform(2, Scalar(2));
  return Agent2<Scalar>(p, typename Agent2<Scalar>::ActorNetwork(shape),
                        typename Agent2<Scalar>::CriticNetwork(shape), gp, gp, {0.5},
                        RandomStream(seed));
}

bool sameExceptWallTime(const TrialStats& a, const TrialStats& b) {
  return a.trial == b.trial && a.trialReturn == b.trialReturn && a.length == b.length &&
         a.success == b.success && a.terminal == b.terminal && a.truncated == b.truncated &&
         a.aborted == b.aborted && a.actorUnits == b.actorUnits && a.criticUnits == b.criticUnits &&
         a.allocations == b.allocations && a.eliminations == b.eliminations &&
         a.actorGrowth == b.actorGrowth && a.criticGrowth == b.criticGrowth &&
         a.skippedUpdates == b.skippedUpdates && a.totalSteps == b.totalSteps;
}

template <class A>
bool sameWeights(const A& x, const A& y) {
  return bitIdentical(x.actorNetwork().weightMatrix(), y.actorNetwork().weightMatrix()) &&
         bitIdentical(x.criticNetwork().weightMatrix(), y.criticNetwork().weightMatrix()) &&
         x.actorNetwork().units() == y.actorNetwork().units() &&
         x.criticNetwork().units() == y.criticNetwork().units() &&
         bitIdentical(x.actorNetwork().weightMatrix(), y.actorNetwork().weightMatrix());
}

std::vector<TrialStats> run(Agent2<>& agent, Index trials, std::uint64_t seed) {
  WallTask task;
  std::vector<TrialStats> out;
  TrainOptions o;
  o.trials = trials;
  o.seed = seed;
  train(agent, task, o, [&](const TrialStats& s) { out.push_back(s); });
  return out;
}

/// A task whose third step returns a NaN state.
struct NanTask {
  using State = Vector<double, 2>;
  using Action = Vector<double, 1>;
  State reset(RandomStream&) {
    k_ = 0;
    return State(0.1, 0.0);
  }
  Transition<State> step(const Action&) {
    Transition<State> t;
    t.next = State(0.1 * ++k_, 0.0);
    if (k_ == 3) t.next(1) = std::numeric_limits<double>::quiet_NaN();
    t.reward = -1.0;
    return t;
  }
  int k_ = 0;
};

/// A task that learns from one start and is judged from another: reset
/// records whether setEvaluation was on; one step per trial.
struct TwoStartTask {
  using State = Vector<double, 2>;
  using Action = Vector<double, 1>;
  State reset(RandomStream&) {
    resets.push_back(evaluating);
    return State(evaluating ? 0.0 : 1.0, 0.0);
  }
  Transition<State> step(const Action&) {
    Transition<State> t;
    t.next = State(0.0, 0.0);
    t.terminal = true;
    return t;
  }
  bool setEvaluation(bool on) { return std::exchange(evaluating, on); }
  bool evaluating = false;
  std::vector<bool> resets;
};
static_assert(HasEvaluationStarts<TwoStartTask>);

}  // namespace

TEST_CASE("evaluateGreedy: a task's setEvaluation is on for its episodes and restored after",
          "[learning][train]") {
  Agent2<> agent = makeAgent(3);
  TwoStartTask task;
  TrainOptions o;
  o.trials = 2;
  train(agent, task, o, [](const TrialStats&) {});
  CHECK(task.resets == std::vector<bool>{false, false});  // learning trials: off

  CHECK(evaluateGreedy(agent, task, 3, 3).episodes == 3);
  CHECK(task.resets == std::vector<bool>{false, false, true, true, true});
  CHECK_FALSE(task.evaluating);  // the previous setting, off, restored

  task.evaluating = true;  // a caller that had it on keeps it on
  (void)evaluateGreedy(agent, task, 1, 3);
  CHECK(task.evaluating);
  CHECK(task.resets.back());
}

TEST_CASE("train() reports per-trial statistics consistent with the steps", "[learning][train]") {
  auto agent = makeAgent(1);
  MinimalTask task;
  TrainOptions o;
  o.trials = 6;
  o.maxStepsPerTrial = 50;
  o.seed = 9;
  std::vector<TrialStats> stats;
  double stepReturn = 0.0;
  Index steps = 0;
  std::vector<double> stepReturns;
  std::vector<Index> stepCounts;
  std::uint64_t allocationsSeen = 0;
  const auto result = train(
      agent, task, o,
      [&](const StepInfo<Agent2<>, MinimalTask>& info) {
        REQUIRE(info.step == steps);
        REQUIRE(info.transition.reward == -info.transition.next(0) * info.transition.next(0));
        stepReturn += info.transition.reward;
        ++steps;
        allocationsSeen += info.result.actorGrowth.allocated + info.result.criticGrowth.allocated;
      },
      [&](const TrialStats& s) {
        stats.push_back(s);
        stepReturns.push_back(stepReturn);
        stepCounts.push_back(steps);
        stepReturn = 0.0;
        steps = 0;
      });
  REQUIRE(result.trials == 6);
  REQUIRE_FALSE(result.stopped);
  REQUIRE(stats.size() == 6);
  std::uint64_t total = 0, allocations = 0;
  for (std::size_t k = 0; k < stats.size(); ++k) {
    const TrialStats& s = stats[k];
    REQUIRE(s.trial == k);
    REQUIRE(s.length == stepCounts[k]);
    REQUIRE(s.length <= 50);
    REQUIRE(s.trialReturn == stepReturns[k]);
    REQUIRE(s.terminal != s.truncated);
    REQUIRE((s.truncated == (s.length == 50)));
    REQUIRE(s.success.has_value());
    total += std::uint64_t(s.length);
    allocations += s.allocations;
    REQUIRE(s.totalSteps == total);
    REQUIRE(s.actorUnits == Index(s.actorGrowth.allocations - s.actorGrowth.eliminations));
    REQUIRE(s.criticUnits == Index(s.criticGrowth.allocations - s.criticGrowth.eliminations));
    REQUIRE(s.wallSeconds >= 0.0);
    REQUIRE(s.skippedUpdates == 0);
  }
  REQUIRE(allocations == allocationsSeen);
  REQUIRE(allocations ==
          stats.back().actorGrowth.allocations + stats.back().criticGrowth.allocations);
  REQUIRE(result.steps == total);
  REQUIRE(agent.counters().trials == 6);

  // a second call continues the global trial numbering
  std::vector<TrialStats> more;
  o.trials = 2;
  train(agent, task, o, [&](const TrialStats& s) { more.push_back(s); });
  REQUIRE(more.at(0).trial == 6);
  REQUIRE(more.at(1).trial == 7);
}

TEST_CASE("a callback stops training with false or TrainControl::Stop", "[learning][train]") {
  WallTask task;
  TrainOptions o;
  o.trials = 10;
  SECTION("trial callback returning false") {
    auto agent = makeAgent(2);
    int seen = 0;
    const auto r = train(agent, task, o, [&](const TrialStats& s) {
      ++seen;
      return s.trial < 2;
    });
    REQUIRE(r.stopped);
    REQUIRE(r.trials == 3);
    REQUIRE(seen == 3);
  }
  SECTION("step callback returning TrainControl::Stop ends the trial at once") {
    auto agent = makeAgent(2);
    std::vector<TrialStats> stats;
    const auto r = train(
        agent, task, o,
        [](const StepInfo<Agent2<>, WallTask>& info) {
          return info.step == 10 ? TrainControl::Stop : TrainControl::Continue;
        },
        [&](const TrialStats& s) { stats.push_back(s); });
    REQUIRE(r.stopped);
    REQUIRE(r.trials == 1);
    REQUIRE(stats.size() == 1);
    REQUIRE(stats[0].length == 11);
    REQUIRE_FALSE(stats[0].terminal);
    REQUIRE_FALSE(stats[0].truncated);
    REQUIRE_FALSE(stats[0].success.has_value());  // WallTask has no success() hook
  }
  SECTION("bad options are rejected in one message") {
    auto agent = makeAgent(2);
    TrainOptions bad;
    bad.trials = -1;
    bad.maxStepsPerTrial = -5;
    REQUIRE_THROWS_WITH(train(agent, task, bad),
                        "TrainOptions: trials must be >= 0, got -1; maxStepsPerTrial must be >= "
                        "0 (0 = no limit), got -5");
  }
}

TEST_CASE("a non-finite state from the task aborts the trial after a skipped update",
          "[learning][train][reliability][L5]") {
  auto agent = makeAgent(3);
  NanTask task;
  TrainOptions o;
  o.trials = 2;
  std::vector<TrialStats> stats;
  train(agent, task, o, [&](const TrialStats& s) { stats.push_back(s); });
  REQUIRE(stats.size() == 2);
  for (const auto& s : stats) {
    REQUIRE(s.aborted);
    REQUIRE(s.length == 3);
    REQUIRE(s.skippedUpdates == 1);
  }
  REQUIRE(agent.counters().skippedUpdates == 2);
}

TEST_CASE("same seed, same trials and weights, another seed, different (L6)",
          "[learning][train][reliability][L6]") {
  const std::uint64_t seed = aegsbfn::test::testSeed(21);
  auto a = makeAgent(seed), b = makeAgent(seed), c = makeAgent(seed + 1);
  const auto sa = run(a, 40, seed), sb = run(b, 40, seed), sc = run(c, 40, seed + 1);
  REQUIRE(sa.size() == 40);
  bool allSame = true, anyDifferent = false;
  for (std::size_t k = 0; k < sa.size(); ++k) {
    allSame = allSame && sameExceptWallTime(sa[k], sb[k]);
    anyDifferent = anyDifferent || !sameExceptWallTime(sa[k], sc[k]);
  }
  REQUIRE(allSame);
  REQUIRE(sameWeights(a, b));
  REQUIRE(a.rng() == b.rng());
  REQUIRE(anyDifferent);
  REQUIRE_FALSE(sameWeights(a, c));
  REQUIRE(a.actorGrowth().counters().allocations > 0);
}

TEST_CASE("N trials, copy of the persistent state into a fresh agent, N more == 2N straight",
          "[learning][train][reliability][L6]") {
  const std::uint64_t seed = aegsbfn::test::testSeed(22);
  auto straight = makeAgent(seed);
  const auto all = run(straight, 30, seed);

  auto first = makeAgent(seed);
  run(first, 15, seed);
  REQUIRE_FALSE(first.inTrial());
  // what a checkpoint holds: networks, growth and noise states, rng, counters
  auto resumed = makeAgent(12345);  // a different seed: everything must come from `first`
  resumed.actorNetwork() = first.actorNetwork();
  resumed.criticNetwork() = first.criticNetwork();
  resumed.actorGrowth().restore(first.actorGrowth().state());
  resumed.criticGrowth().restore(first.criticGrowth().state());
  resumed.noise().restore(first.noise().state());
  resumed.rng().setState(first.rng().state());
  resumed.restoreCounters(first.counters());
  const auto rest = run(resumed, 15, seed);
  REQUIRE(rest.size() == 15);
  for (std::size_t k = 0; k < rest.size(); ++k) {
    INFO("trial " << rest[k].trial);
    REQUIRE(sameExceptWallTime(rest[k], all[15 + k]));
  }
  REQUIRE(sameWeights(resumed, straight));
}

TEST_CASE("learning on WallTask beats an untrained learner by a wide margin",
          "[learning][train][outcome]") {
  // 1000 trials (200 000 steps) per seed, five fixed seeds; the untrained
  // baseline is the same agent with alpha = beta = 0 (same exploration
  // noise, weights stay 0). Measured with this configuration (g++ 12 -O2):
  // trained last-20 means -19.8 -30.4 -28.3 -13.5 -219.1, untrained -153.7
  // -195.3 -200.3 -198.1 -240.8 (printed below).
  std::vector<double> trained, untrained;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (bool learn : {true, false}) {
      auto agent = learn ? makeAgent(seed) : makeAgent(seed, 0.0, 0.0);
      const auto stats = run(agent, 1000, seed);
      double sum = 0.0;
      for (std::size_t k = stats.size() - 20; k < stats.size(); ++k) sum += stats[k].trialReturn;
      (learn ? trained : untrained).push_back(sum / 20.0);
    }
    std::cout << "seed " << seed << ": last-20 mean return trained " << trained.back()
              << ", untrained " << untrained.back() << "\n";
  }
  const double bestUntrained = *std::max_element(untrained.begin(), untrained.end());
  REQUIRE(bestUntrained < -120.0);
  const auto good =
      std::count_if(trained.begin(), trained.end(), [](double r) { return r > -60.0; });
  REQUIRE(good >= 4);
  std::vector<double> sorted = trained;
  std::sort(sorted.begin(), sorted.end());
  REQUIRE(sorted[2] > bestUntrained + 100.0);  // the median beats every untrained seed
}

TEST_CASE("a float agent trains on a double task", "[learning][train]") {
  auto agent = makeAgent<float>(4);
  WallTask task;
  TrainOptions o;
  o.trials = 50;
  std::vector<TrialStats> stats;
  train(agent, task, o, [&](const TrialStats& s) { stats.push_back(s); });
  REQUIRE(stats.size() == 50);
  REQUIRE(agent.actorNetwork().weightMatrix().allFinite());
  REQUIRE(agent.criticNetwork().weightMatrix().allFinite());
  REQUIRE(agent.counters().steps == 50 * 200);
}
