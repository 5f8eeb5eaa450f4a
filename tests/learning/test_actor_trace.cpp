// The opt-in actor eligibility trace (GullapalliParams::lambda, decay
// gamma * lambda with the learner's gamma): off by default and then exactly
// eq. 4; on, two steps against values computed by hand from
//   e_ij <- gamma * lambda * e_ij + n_j b_i,   w_ij += alpha delta e_ij;
// reset at a trial start; bad values are rejected.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "learning_test_support.hpp"

using namespace aegsbfn;
using aegsbfn::test::ScriptedNoise;

namespace {

using Agent = ActorCritic<2, 2, NoGrowth, NoGrowth, ScriptedNoise>;

const Eigen::Vector2d kCentres[2] = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.5, 0.5)};
const double kV[2] = {0.5, -0.2};
const double kW[2][2] = {{0.3, -0.1}, {0.2, 0.5}};

Agent makeAgent(double actorLambda, std::vector<std::vector<double>> noise) {
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  Agent::ActorNetwork actor(shape, 2);
  Agent::CriticNetwork critic(shape);
  for (int i = 0; i < 2; ++i) {
    actor.addUnit(kCentres[i]);
    critic.addUnit(kCentres[i]);
    critic.weights(i)(0) = kV[i];
    actor.weights(i)(0) = kW[i][0];
    actor.weights(i)(1) = kW[i][1];
  }
  ActorCriticParams p;
  p.actor.uMax = {0.5, 2.0};
  p.actor.lambda = actorLambda;
  return Agent(p, std::move(actor), std::move(critic), {}, {}, {std::move(noise)}, RandomStream(1));
}

// b_i(s) by eqs. 8-9 with M = I.
std::vector<double> basis(const Eigen::Vector2d& s) {
  std::vector<double> a(2);
  for (int i = 0; i < 2; ++i) a[std::size_t(i)] = std::exp(-0.5 * (s - kCentres[i]).squaredNorm());
  const double sum = a[0] + a[1];
  return {a[0] / sum, a[1] / sum};
}

double value(const Agent& agent, const std::vector<double>& b) {
  return agent.criticNetwork().weights(0)(0) * b[0] + agent.criticNetwork().weights(1)(0) * b[1];
}

}  // namespace

TEST_CASE("actor trace: off by default, the update is eq. 4 and leaves the trace array alone",
          "[learning][actor_trace]") {
  CHECK(ActorCriticParams{}.actor.lambda == 0.0);
  CHECK(GullapalliParams{}.lambda == 0.0);
  Agent agent = makeAgent(0.0, {{0.4, -0.7}, {-0.2, 0.3}});
  const Eigen::Vector2d s0(0.3, 0.3), s1(0.6, 0.6), s2(0.1, 0.1);
  const auto b0 = basis(s0), b1 = basis(s1);
  agent.beginTrial(s0);
  agent.act(s0);
  const double d1 = double(agent.learn(0.7, s1, false, false).delta);
  agent.act(s1);
  const double d2 = double(agent.learn(0.2, s2, false, false).delta);
  for (int i = 0; i < 2; ++i) {
    const auto k = std::size_t(i);
    CHECK(agent.actorNetwork().weights(i)(0) ==
          Approx(kW[i][0] + 0.1 * d1 * 0.4 * b0[k] + 0.1 * d2 * -0.2 * b1[k]).epsilon(1e-12));
    CHECK(agent.actorNetwork().weights(i)(1) ==
          Approx(kW[i][1] + 0.1 * d1 * -0.7 * b0[k] + 0.1 * d2 * 0.3 * b1[k]).epsilon(1e-12));
  }
  CHECK(agent.actorNetwork().eligibility().isZero(0));
}

TEST_CASE("actor trace: two steps by hand, and a new trial clears it", "[learning][actor_trace]") {
  const double lambda = 0.8, decay = 0.9 * lambda;
  Agent agent = makeAgent(lambda, {{0.4, -0.7}, {-0.2, 0.3}, {1.0, 1.0}});
  CHECK(agent.actor().traceDecay() == Approx(decay));
  const Eigen::Vector2d s0(0.3, 0.3), s1(0.6, 0.6), s2(0.1, 0.1);
  const auto b0 = basis(s0), b1 = basis(s1), b2 = basis(s2);
  const double n[2][2] = {{0.4, -0.7}, {-0.2, 0.3}};

  agent.beginTrial(s0);
  const double V0 = value(agent, b0), V1 = value(agent, b1);
  agent.act(s0);
  const auto r1 = agent.learn(0.7, s1, false, false);
  const double d1 = 0.7 + 0.9 * V1 - V0;
  REQUIRE(double(r1.delta) == Approx(d1).epsilon(1e-12));
  double e[2][2], w[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      e[i][j] = n[0][j] * b0[std::size_t(i)];
      w[i][j] = kW[i][j] + 0.1 * d1 * e[i][j];
      CHECK(agent.actorNetwork().eligibility()(i, j) == Approx(e[i][j]).epsilon(1e-12));
      CHECK(agent.actorNetwork().weights(i)(j) == Approx(w[i][j]).epsilon(1e-12));
    }

  const double V1now = value(agent, b1), V2 = value(agent, b2);
  agent.act(s1);
  const auto r2 = agent.learn(0.2, s2, false, false);
  const double d2 = 0.2 + 0.9 * V2 - V1now;
  REQUIRE(double(r2.delta) == Approx(d2).epsilon(1e-12));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      // the first step's noise is credited again with the second TD error
      e[i][j] = decay * e[i][j] + n[1][j] * b1[std::size_t(i)];
      w[i][j] += 0.1 * d2 * e[i][j];
      CHECK(agent.actorNetwork().eligibility()(i, j) == Approx(e[i][j]).epsilon(1e-12));
      CHECK(agent.actorNetwork().weights(i)(j) == Approx(w[i][j]).epsilon(1e-12));
    }

  agent.act(s2);
  agent.learn(-1.0, s0, true, false);
  REQUIRE_FALSE(agent.actorNetwork().eligibility().isZero(0));
  agent.beginTrial(s0);
  CHECK(agent.actorNetwork().eligibility().isZero(0));
}

TEST_CASE("actor trace: setActorLambda switches it between trials, bad values are refused",
          "[learning][actor_trace]") {
  Agent agent = makeAgent(0.0, {{0.4, -0.7}, {-0.2, 0.3}});
  agent.setActorLambda(0.5);
  CHECK(agent.params().actor.lambda == 0.5);
  CHECK(agent.actor().traceDecay() == Approx(0.45));
  const Eigen::Vector2d s0(0.3, 0.3), s1(0.6, 0.6), s2(0.1, 0.1);
  agent.beginTrial(s0);
  agent.act(s0);
  agent.learn(0.7, s1, false, false);
  agent.act(s1);
  agent.learn(0.2, s2, false, false);
  const auto b0 = basis(s0), b1 = basis(s1);
  CHECK(agent.actorNetwork().eligibility()(1, 0) == Approx(0.45 * 0.4 * b0[1] - 0.2 * b1[1]));

  REQUIRE_THROWS_AS(agent.setActorLambda(1.5), std::invalid_argument);
  REQUIRE_THROWS_AS(agent.setActorLambda(-0.1), std::invalid_argument);
  REQUIRE_THROWS_AS(agent.setActorLambda(std::nan("")), std::invalid_argument);
  CHECK(agent.params().actor.lambda == 0.5);  // unchanged after a refusal
  CHECK(agent.actor().params().lambda == 0.5);
  CHECK(agent.actor().traceDecay() == Approx(0.45));

  ActorCriticParams p;
  p.critic.gamma = 1.0;
  p.actor.lambda = 1.0;  // decay 1: the trace would never fade
  ProblemList problems("test");
  p.validate(problems, 2);
  REQUIRE_THROWS_WITH(problems.throwIfAny(),
                      "test: the actor trace decay gamma * lambda must be < 1, got 1");
  p.actor.lambda = 2.0;
  ProblemList more("test");
  p.validate(more, 2);
  try {
    more.throwIfAny();
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("actor lambda must be in [0, 1], got 2") != std::string::npos);
  }
}
