// Success settling (exploration that settles with the recent success rate)
// and ValueScaledLowPassNoise's trial scale: the factor against its formula
// over a hand-worked sequence, the ring's window, off = bit for bit the
// unscaled noise, the scaled draws exactly m times the unscaled ones, the
// train() callback on a task that always succeeds, the greedy gating, and
// bad parameters.
#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/success_settling.hpp"
#include "aegsbfn/learning/train.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "learning_test_support.hpp"
#include "succeeding_task.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::bitIdentical;

TEST_CASE("SuccessSettling: m = 1 - (1 - floor) S / window over a worked sequence",
          "[learning][settling]") {
  SuccessSettling s({.window = 4, .floor = 0.2});
  CHECK(s.enabled());
  CHECK(s.scale() == 1.0);
  // outcomes:  T     F     T     T     F     F     F     F
  // S after:   1     1     2     3     2     2     1     0   (window of 4)
  const std::vector<bool> outcomes{true, false, true, true, false, false, false, false};
  const std::vector<int> expectedS{1, 1, 2, 3, 2, 2, 1, 0};
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    s.record(outcomes[k]);
    INFO("after trial " << k + 1);
    CHECK(s.successes() == expectedS[k]);
    CHECK(s.scale() == Approx(1.0 - 0.8 * expectedS[k] / 4.0).epsilon(1e-15));
  }
  CHECK(s.trials() == 8);
  CHECK(s.scale() == 1.0);  // no success in the window: exactly 1
  for (int k = 0; k < 4; ++k) s.record(true);
  CHECK(s.scale() == Approx(0.2).epsilon(1e-15));  // a full window of successes: the floor
}

TEST_CASE("SuccessSettling: floor 1 is off, m stays exactly 1", "[learning][settling]") {
  SuccessSettling s;  // defaults: window 100, floor 1
  CHECK_FALSE(s.enabled());
  for (int k = 0; k < 150; ++k) s.record(k % 3 != 0);
  CHECK(s.successes() == 67);  // 100 trials 50..149: k % 3 != 0 for 67 of them
  CHECK(s.scale() == 1.0);
}

TEST_CASE("SuccessSettling: bad parameters name what was expected and what came",
          "[learning][settling]") {
  try {
    SuccessSettling s({.window = 0, .floor = 1.5});
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Catch::Contains("window must be >= 1 trial, got 0"));
    CHECK_THAT(m, Catch::Contains("floor must be in [0, 1] (1: off), got 1.5"));
  }
}

TEST_CASE(
    "ValueScaledLowPassNoise: the trial scale multiplies the draws, 1 leaves them bit for bit",
    "[learning][settling][noise]") {
  ValueScaledLowPassNoise::Params p{
      .lowPass = {.sigma = 0.7, .tau = 0.1}, .v0 = -6.0, .v1 = -1.0, .minScale = 0.1};
  ValueScaledLowPassNoise plain(p, 0.01), one(p, 0.01), half(p, 0.01);
  one.setTrialScale(1.0);
  half.setTrialScale(0.5);
  CHECK(half.trialScale() == 0.5);
  RandomStream r1(7), r2(7), r3(7);
  plain.beginTrial(3);
  one.beginTrial(3);
  half.beginTrial(3);
  Eigen::Vector3d a, b, c;
  for (int k = 0; k < 200; ++k) {
    const double value = -7.0 + 0.03 * k;  // through the whole value ramp
    plain.sample(r1, value, a);
    one.sample(r2, value, b);
    half.sample(r3, value, c);
    REQUIRE(bitIdentical(a, b));
    REQUIRE(bitIdentical(Eigen::Vector3d(0.5 * a), c));  // times 0.5 is exact
  }
  CHECK(half.state() == plain.state());  // the filter runs unscaled

  // Both scalings off: LowPassNoise's draws bit for bit.
  ValueScaledLowPassNoise off({.lowPass = {.sigma = 0.7, .tau = 0.1}}, 0.01);
  LowPassNoise low({0.7, 0.1}, 0.01);
  RandomStream r4(9), r5(9);
  off.beginTrial(3);
  low.beginTrial(3);
  for (int k = 0; k < 50; ++k) {
    off.sample(r4, -3.0, a);
    low.sample(r5, -3.0, b);
    REQUIRE(bitIdentical(a, b));
  }

  CHECK_THROWS_WITH(half.setTrialScale(1.5), Catch::Contains("m must be in [0, 1], got 1.5"));
  CHECK(half.trialScale() == 0.5);  // unchanged
}

namespace {
/// One step, always a success: the settling sees a success every trial.
using aegsbfn::test::AlwaysSucceeds;

using SettlingAgent = ActorCritic<2, 1, AGsbfnGrowth, AGsbfnGrowth, ValueScaledLowPassNoise>;

SettlingAgent makeSettlingAgent() {
  ActorCriticParams p;
  p.actor.uMax = {1.0};
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  return SettlingAgent(p, SettlingAgent::ActorNetwork(shape), SettlingAgent::CriticNetwork(shape),
                       {}, {}, {.lowPass = {.sigma = 0.3}}, RandomStream(1));
}
}  // namespace

TEST_CASE("settlingCallback: train() trials settle the agent's noise to the floor",
          "[learning][settling]") {
  SettlingAgent agent = makeSettlingAgent();
  SuccessSettling settling({.window = 10, .floor = 0.25});
  AlwaysSucceeds task;
  TrainOptions o;
  o.trials = 5;
  train(agent, task, o, settlingCallback(settling, agent));
  CHECK(agent.noise().trialScale() == Approx(1.0 - 0.75 * 5.0 / 10.0).epsilon(1e-15));
  o.trials = 20;
  train(agent, task, o, settlingCallback(settling, agent));
  CHECK(agent.noise().trialScale() == Approx(0.25).epsilon(1e-15));
  CHECK(settling.trials() == 25);
}

TEST_CASE(
    "greedy gating: a greedy episode after every N-th trial is what the settling records, "
    "and it leaves the agent's counters as they are",
    "[learning][settling]") {
  SettlingAgent agent = makeSettlingAgent();
  SuccessSettling settling({.window = 10, .floor = 0.25});
  AlwaysSucceeds task;

  // one step at a time: nothing before trial 3, then one success per 3 trials
  CHECK_FALSE(settleOnGreedyEpisode(settling, agent, task, 0, 3, 5).has_value());
  CHECK_FALSE(settleOnGreedyEpisode(settling, agent, task, 2, 3, 5).has_value());
  const auto before = agent.counters();
  const std::optional<bool> third = settleOnGreedyEpisode(settling, agent, task, 3, 3, 5);
  REQUIRE(third.has_value());
  CHECK(*third);
  CHECK(agent.counters().steps == before.steps);  // the greedy episode does not learn
  CHECK(agent.counters().trials == before.trials);
  CHECK(settling.trials() == 1);
  CHECK(agent.noise().trialScale() == Approx(1.0 - 0.75 / 10.0).epsilon(1e-15));

  // as train()'s callback: 9 trials, greedy episodes after trials 3, 6 and 9
  TrainOptions o;
  o.trials = 9;
  train(agent, task, o, greedySettlingCallback(settling, agent, task, 3, 5));
  CHECK(settling.trials() == 4);
  CHECK(agent.noise().trialScale() == Approx(1.0 - 0.75 * 4.0 / 10.0).epsilon(1e-15));

  CHECK_THROWS_WITH(settleOnGreedyEpisode(settling, agent, task, 3, 0, 5),
                    Catch::Contains("every must be >= 1 trial, got 0"));
  CHECK_THROWS_WITH((void)greedySettlingCallback(settling, agent, task, -2, 5),
                    Catch::Contains("every must be >= 1 trial, got -2"));
}

TEST_CASE(
    "SuccessSettling counts the successes in a row, and greedySettlingCallback with stopWhenKept K "
    "ends train() after the trial of the K-th greedy success in a row",
    "[learning][settling]") {
  SuccessSettling s({.window = 3, .floor = 0.0});
  CHECK(s.successesInARow() == 0);
  for (const bool ok : {true, true, false, true, true, true, true}) s.record(ok);
  CHECK(s.successesInARow() == 4);  // beyond the window: the count is not the ring's
  CHECK(s.successes() == 3);
  s.record(false);
  CHECK(s.successesInARow() == 0);

  // greedy episodes after trials 3, 6, 9, ...: the 4th success in a row is after trial 12
  SettlingAgent agent = makeSettlingAgent();
  SuccessSettling settling({.window = 1, .floor = 0.0});
  AlwaysSucceeds task;
  TrainOptions o;
  o.trials = 30;
  const TrainResult r =
      train(agent, task, o, greedySettlingCallback(settling, agent, task, 3, 5, 4));
  CHECK(r.stopped);
  CHECK(agent.counters().trials == 12);
  CHECK(settling.trials() == 4);
  CHECK(settling.successesInARow() == 4);
  CHECK(agent.noise().trialScale() == 0.0);  // the lock: floor 0, window 1

  // 0 never stops; a negative K is refused, named
  SettlingAgent b = makeSettlingAgent();
  SuccessSettling again({.window = 1, .floor = 0.0});
  const TrainResult full = train(b, task, o, greedySettlingCallback(again, b, task, 3, 5, 0));
  CHECK_FALSE(full.stopped);
  CHECK(b.counters().trials == 30);
  CHECK_THROWS_WITH((void)greedySettlingCallback(again, b, task, 3, 5, -1),
                    Catch::Contains("stopWhenKept must be >= 0 (0: never), got -1"));
}

TEST_CASE(
    "settleOnGreedyCheck records every episode of a check in order, only on the check's trials, "
    "and a window of E outcomes is the last check of E episodes",
    "[learning][settling]") {
  SettlingAgent agent = makeSettlingAgent();
  SuccessSettling settling({.window = 3, .floor = 0.0});  // a window of one 3-episode check
  int calls = 0;
  std::vector<std::vector<bool>> checks{
      {true, false, true}, {true, true, true}, {false, true, true}};
  auto check = [&] {
    EvalResult r;
    r.succeeded = checks.at(std::size_t(calls++));
    r.episodes = Index(r.succeeded.size());
    for (const bool ok : r.succeeded) r.successes += ok ? 1 : 0;
    return r;
  };
  CHECK_FALSE(settleOnGreedyCheck(settling, agent, 4, 5, check).has_value());
  CHECK(calls == 0);  // not a check's trial: the check is not run
  const std::optional<EvalResult> first = settleOnGreedyCheck(settling, agent, 5, 5, check);
  REQUIRE(first.has_value());
  CHECK(first->successes == 2);
  CHECK(settling.trials() == 3);
  CHECK(settling.successes() == 2);
  CHECK(settling.successesInARow() == 1);  // the last episode only: the order is kept
  CHECK(agent.noise().trialScale() == Approx(1.0 - 2.0 / 3.0).epsilon(1e-15));
  (void)settleOnGreedyCheck(settling, agent, 10, 5, check);
  CHECK(settling.successesInARow() == 4);
  CHECK(agent.noise().trialScale() == 0.0);  // all of the last check stood: the lock
  (void)settleOnGreedyCheck(settling, agent, 15, 5, check);
  CHECK(settling.successesInARow() == 2);
  CHECK(settling.successes() == 2);  // the window is the last check alone
  CHECK(agent.noise().trialScale() == Approx(1.0 / 3.0).epsilon(1e-15));
  CHECK(calls == 3);
  CHECK_THROWS_WITH(settleOnGreedyCheck(settling, agent, 5, 0, check),
                    Catch::Contains("settleOnGreedyCheck: every must be >= 1 trial, got 0"));
}
