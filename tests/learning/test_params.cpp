// ActorCriticParams: the paper's defaults, each in its part's struct;
// validation at construction with every problem in one message; the agent's
// dt and gamma handed to the parts that need them.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"

using namespace aegsbfn;

TEST_CASE("ActorCriticParams defaults are the paper's", "[learning][params]") {
  const ActorCriticParams p;
  REQUIRE(p.critic.gamma == 0.9);
  REQUIRE(p.actor.alpha == 0.1);
  REQUIRE(p.critic.beta == 0.02);
  REQUIRE(p.critic.lambda == 0.6);
  REQUIRE(p.dt == 0.01);
  REQUIRE(p.actor.uMax.size() == 1);
  REQUIRE(p.actor.uMax[0] == Approx(std::numbers::pi / 36));
  REQUIRE(p.actor.lambda == 0.0);
  REQUIRE(p.critic.traceOrder == TraceUpdateOrder::AfterValueUpdate);
}

TEST_CASE("ActorCritic validates its parameters in one message", "[learning][params]") {
  using Agent = ActorCritic<2, 3, AGsbfnGrowth, AeGsbfnGrowth, LowPassNoise>;
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  auto build = [&](const ActorCriticParams& p) {
    return Agent(p, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), {}, {}, {},
                 RandomStream(1));
  };
  REQUIRE_NOTHROW(build(ActorCriticParams{}));

  ActorCriticParams bad;
  bad.critic.gamma = 1.5;
  bad.critic.beta = -0.1;
  bad.critic.lambda = std::nan("");
  bad.actor.alpha = INFINITY;
  bad.actor.uMax = {1.0, 2.0};
  bad.dt = 0.0;
  REQUIRE_THROWS_WITH(
      build(bad),
      "ActorCritic::Params: gamma must be in [0, 1], got 1.5; beta must be finite and >= 0, "
      "got -0.10000000000000001; lambda must be in [0, 1], got nan; alpha must be finite and "
      ">= 0, got inf; uMax must have 1 or 3 (action dimension) entries, got 2; dt must be "
      "finite and > 0, got 0");

  ActorCriticParams badBound;
  badBound.actor.uMax = {0.1, -1.0, 0.2};
  REQUIRE_THROWS_WITH(build(badBound),
                      "ActorCritic::Params: uMax[1] must be finite and > 0, got -1");

  ActorCriticParams badTrace;
  badTrace.actor.lambda = 1.5;
  REQUIRE_THROWS_WITH(build(badTrace),
                      "ActorCritic::Params: actor lambda must be in [0, 1], got 1.5");
}

TEST_CASE("the agent hands its dt to the policies that count time, and gamma to the actor",
          "[learning][params]") {
  using Agent = ActorCritic<2, 3, AGsbfnGrowth, AeGsbfnGrowth, LowPassNoise>;
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  ActorCriticParams p;
  p.dt = 0.02;
  p.critic.gamma = 0.8;
  p.actor.lambda = 0.5;
  AeGsbfnGrowth::Params gp;
  gp.tAdd = 0.5;
  Agent agent(p, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), {}, gp,
              {.sigma = 0.4, .tau = 0.1}, RandomStream(1));
  CHECK(agent.criticGrowth().dt() == 0.02);
  CHECK(agent.criticGrowth().allocationBlockSteps() == 25);  // floor(0.5 / 0.02)
  CHECK(agent.criticGrowth().eraseAgeSteps() == 150);        // floor(3 / 0.02)
  CHECK(agent.noise().dt() == 0.02);
  CHECK(agent.noise().decay() == std::exp(-0.02 / 0.1));
  CHECK(agent.actor().traceDecay() == 0.8 * 0.5);
}

TEST_CASE("actor and critic networks must share the state dimension", "[learning][params]") {
  using Agent = ActorCritic<Dynamic, 1, AGsbfnGrowth, AGsbfnGrowth, WhiteGaussianNoise>;
  REQUIRE_THROWS_WITH(
      Agent(ActorCriticParams{}, Agent::ActorNetwork(ShapeMatrix<Dynamic>::uniform(2, 1.0)),
            Agent::CriticNetwork(ShapeMatrix<Dynamic>::uniform(3, 1.0)), {}, {}, {},
            RandomStream(1)),
      "ActorCritic::Params: actor network state dimension 2 differs from critic network "
      "state dimension 3");
}

TEST_CASE("the critic and actor validate their own parameters too", "[learning][params]") {
  using Critic = TdLambdaCritic<2, AGsbfnGrowth>;
  TdLambdaParams p;
  p.lambda = -0.1;
  REQUIRE_THROWS_WITH(Critic(Critic::Network(ShapeMatrix<2>::uniform(2, 1.0)), AGsbfnGrowth{}, p),
                      "TdLambdaCritic::Params: lambda must be in [0, 1], got -0.10000000000000001");
  using Actor = GullapalliActor<2, 2, AGsbfnGrowth>;
  GullapalliParams a;
  a.uMax = {};
  REQUIRE_THROWS_WITH(
      Actor(Actor::Network(ShapeMatrix<2>::uniform(2, 1.0)), AGsbfnGrowth{}, a, 0.9),
      "GullapalliActor::Params: uMax must have 1 or 2 (action dimension) entries, got 0");
}
