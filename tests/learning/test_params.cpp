// ActorCriticParams: the paper's defaults, and validation at construction
// with every problem in one message.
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
  REQUIRE(p.gamma == 0.9);
  REQUIRE(p.alpha == 0.1);
  REQUIRE(p.beta == 0.02);
  REQUIRE(p.lambda == 0.6);
  REQUIRE(p.dt == 0.01);
  REQUIRE(p.uMax.size() == 1);
  REQUIRE(p.uMax[0] == Approx(std::numbers::pi / 36));
  REQUIRE(p.traceOrder == TraceUpdateOrder::AfterValueUpdate);
}

TEST_CASE("ActorCritic validates its parameters in one message", "[learning][params]") {
  using Agent = ActorCritic<2, 3, AGsbfnGrowth, AeGsbfnGrowth, LowPassNoise>;
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  auto build = [&](const ActorCriticParams& p, AeGsbfnGrowth::Params gp = {},
                   LowPassNoise::Params np = {}) {
    return Agent(p, Agent::ActorNetwork(shape, 3), Agent::CriticNetwork(shape), AGsbfnGrowth{},
                 AeGsbfnGrowth(gp), LowPassNoise(np), RandomStream(1));
  };
  REQUIRE_NOTHROW(build(ActorCriticParams{}));

  ActorCriticParams bad;
  bad.gamma = 1.5;
  bad.beta = -0.1;
  bad.lambda = std::nan("");
  bad.alpha = INFINITY;
  bad.uMax = {1.0, 2.0};
  bad.dt = 0.0;
  REQUIRE_THROWS_WITH(
      build(bad),
      "ActorCritic::Params: gamma must be in [0, 1], got 1.5; beta must be finite and >= 0, "
      "got -0.10000000000000001; lambda must be in [0, 1], got nan; alpha must be finite and "
      ">= 0, got inf; uMax must have 1 or 3 (action dimension) entries, got 2; dt must be "
      "finite and > 0, got 0");

  ActorCriticParams badBound;
  badBound.uMax = {0.1, -1.0, 0.2};
  REQUIRE_THROWS_WITH(build(badBound),
                      "ActorCritic::Params: uMax[1] must be finite and > 0, got -1");

  // policies with a control period must share the agent's
  AeGsbfnGrowth::Params gp;
  gp.dt = 0.02;
  LowPassNoise::Params np;
  np.dt = 0.05;
  REQUIRE_THROWS_WITH(build(ActorCriticParams{}, gp, np),
                      "ActorCritic::Params: critic growth dt = 0.02 differs from dt = "
                      "0.01; noise dt = 0.050000000000000003 differs from dt = 0.01");
}

TEST_CASE("actor and critic networks must share the state dimension", "[learning][params]") {
  using Agent = ActorCritic<Dynamic, 1, AGsbfnGrowth, AGsbfnGrowth, WhiteGaussianNoise>;
  REQUIRE_THROWS_WITH(
      Agent(ActorCriticParams{}, Agent::ActorNetwork(ShapeMatrix<Dynamic>::uniform(2, 1.0)),
            Agent::CriticNetwork(ShapeMatrix<Dynamic>::uniform(3, 1.0)), AGsbfnGrowth{},
            AGsbfnGrowth{}, WhiteGaussianNoise{}, RandomStream(1)),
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
  REQUIRE_THROWS_WITH(Actor(Actor::Network(ShapeMatrix<2>::uniform(2, 1.0)), AGsbfnGrowth{}, a),
                      "GullapalliActor::Params: uMax must have 1 or 2 (action dimension) "
                      "entries, got 0");
}
