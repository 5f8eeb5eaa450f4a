// One control step of the actor-critic against values computed by hand from
// the paper's equations (1)-(6), on networks with two hand-placed units, over
// every state dimension and scalar of the shared instantiation list.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "aegsbfn/growth/a_gsbfn.hpp"
#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "learning_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::RecordingGrowth;
using aegsbfn::test::ScriptedNoise;
using aegsbfn::test::Tolerance;

namespace {

// b_i(s) straight from eqs. 8-9 with M = I, in double (the oracle).
std::vector<double> basisOracle(const std::vector<VectorX<double>>& centres,
                                const VectorX<double>& s) {
  std::vector<double> a;
  double sum = 0.0;
  for (const auto& c : centres) {
    a.push_back(std::exp(-0.5 * (s - c).squaredNorm()));
    sum += a.back();
  }
  for (double& x : a) x /= sum;
  return a;
}

double dot(const std::vector<double>& x, const std::vector<double>& y) {
  double r = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) r += x[i] * y[i];
  return r;
}

double g(double x) {
  return 2.0 / (1.0 + std::exp(-x)) - 1.0;
}

template <class Config>
struct Fixture {
  using Scalar = typename Config::Scalar;
  static constexpr int D = Config::StateDim;
  using Agent = ActorCritic<D, 2, RecordingGrowth, RecordingGrowth, ScriptedNoise, Scalar>;
  using State = Vector<Scalar, D>;
  const Index n = Config::runtimeStateDim;
  std::vector<VectorX<double>> centres{VectorX<double>::Zero(n), VectorX<double>::Constant(n, 0.5)};
  State s0 = State::Constant(n, Scalar(0.3));
  State s1 = State::Constant(n, Scalar(0.6));
  State s2 = State::Constant(n, Scalar(0.1));
  std::vector<double> v{0.5, -0.2};                // critic weights
  std::vector<std::vector<double>> w{{0.3, -0.1},  // actor weights, unit 0
                                     {0.2, 0.5}};  // unit 1

  Agent make(TraceUpdateOrder order, std::vector<std::vector<double>> noise) {
    auto shape = ShapeMatrix<D, Scalar>::uniform(n, Scalar(1));
    typename Agent::ActorNetwork actorNet(shape, 2);
    typename Agent::CriticNetwork criticNet(shape);
    for (int i = 0; i < 2; ++i) {
      const VectorX<Scalar> c = centres[i].template cast<Scalar>();
      actorNet.addUnit(c);
      criticNet.addUnit(c);
      criticNet.weights(i)(0) = Scalar(v[i]);
      actorNet.weights(i)(0) = Scalar(w[i][0]);
      actorNet.weights(i)(1) = Scalar(w[i][1]);
    }
    ActorCriticParams p;
    p.actor.uMax = {0.5, 2.0};
    p.critic.traceOrder = order;
    return Agent(p, std::move(actorNet), std::move(criticNet), {}, {}, {std::move(noise)},
                 RandomStream(1));
  }

  std::vector<double> b(const State& s) const {
    return basisOracle(centres, s.template cast<double>());
  }
};

template <class Scalar>
Approx near(double x) {
  return Approx(x)
      .epsilon(10 * Tolerance<Scalar>::relative)
      .margin(10 * Tolerance<Scalar>::absolute);
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("one step in the paper's order: eqs. 1, 2, 4, 5, 6 by hand",
                        "[learning][actor_critic]", aegsbfn::test::AllConfigs) {
  using Scalar = typename TestType::Scalar;
  Fixture<TestType> f;
  auto agent = f.make(TraceUpdateOrder::AfterValueUpdate, {{0.4, -0.7}, {-0.2, 0.3}});
  const auto b0 = f.b(f.s0), b1 = f.b(f.s1), b2 = f.b(f.s2);
  const double V0 = dot(f.v, b0), V1 = dot(f.v, b1), V2 = dot(f.v, b2);

  agent.beginTrial(f.s0);
  REQUIRE(agent.inTrial());
  REQUIRE(double(agent.currentValue()) == near<Scalar>(V0));

  // eq. 1
  const auto u = agent.act(f.s0);
  REQUIRE(agent.noise().lastValue == near<Scalar>(V0));  // the noise policy sees V(s(t))
  const double y0 = f.w[0][0] * b0[0] + f.w[1][0] * b0[1];
  const double y1 = f.w[0][1] * b0[0] + f.w[1][1] * b0[1];
  REQUIRE(double(u(0)) == near<Scalar>(0.5 * g(y0 + 0.4)));
  REQUIRE(double(u(1)) == near<Scalar>(2.0 * g(y1 - 0.7)));

  // eq. 2, then eq. 4; eq. 5 uses e = 0 (no change), eq. 6 sets e = b(s0)
  const auto r1 = agent.learn(0.7, f.s1, false, false);
  const double delta1 = 0.7 + 0.9 * V1 - V0;
  REQUIRE_FALSE(r1.skipped);
  REQUIRE(double(r1.value) == near<Scalar>(V0));
  REQUIRE(double(r1.nextValue) == near<Scalar>(V1));
  REQUIRE(double(r1.delta) == near<Scalar>(delta1));
  const auto& W = agent.actorNetwork();
  for (int i = 0; i < 2; ++i) {
    REQUIRE(double(W.weights(i)(0)) == near<Scalar>(f.w[i][0] + 0.1 * delta1 * 0.4 * b0[i]));
    REQUIRE(double(W.weights(i)(1)) == near<Scalar>(f.w[i][1] + 0.1 * delta1 * -0.7 * b0[i]));
    REQUIRE(double(agent.criticNetwork().weights(i)(0)) == near<Scalar>(f.v[i]));
    REQUIRE(double(agent.criticNetwork().eligibility()(i, 0)) == near<Scalar>(b0[i]));
  }
  // h(t): delta at the critic, max_j |delta n_j| at the actor, both at s(t)
  REQUIRE(agent.criticGrowth().hs.size() == 1);
  REQUIRE(agent.criticGrowth().hs[0] == near<Scalar>(delta1));
  REQUIRE(agent.actorGrowth().hs[0] == near<Scalar>(std::abs(delta1) * 0.7));
  REQUIRE(agent.criticGrowth().stateSeen(0) == near<Scalar>(0.3));
  REQUIRE_FALSE(agent.criticGrowth().staleWorkspace);
  REQUIRE(double(agent.currentValue()) == near<Scalar>(V1));

  // second step ends by truncation: still bootstraps from V(s2)
  agent.act(f.s1);
  const auto r2 = agent.learn(-0.3, f.s2, false, true);
  const double delta2 = -0.3 + 0.9 * V2 - V1;
  REQUIRE(double(r2.delta) == near<Scalar>(delta2));
  REQUIRE(r2.trialEnded);
  REQUIRE_FALSE(agent.inTrial());
  for (int i = 0; i < 2; ++i) {
    REQUIRE(double(agent.criticNetwork().weights(i)(0)) ==
            near<Scalar>(f.v[i] + 0.02 * delta2 * b0[i]));
    REQUIRE(double(agent.criticNetwork().eligibility()(i, 0)) ==
            near<Scalar>(0.9 * 0.6 * b0[i] + b1[i]));
  }
  REQUIRE(agent.counters().steps == 2);
  REQUIRE(agent.counters().skippedUpdates == 0);
  REQUIRE_THROWS_AS(agent.act(f.s2), std::logic_error);  // the trial is over

  // a new trial resets e; a terminal step uses V(s(t+1)) = 0
  agent.beginTrial(f.s0);
  REQUIRE(agent.criticNetwork().eligibility().isZero(0));
  REQUIRE(agent.criticGrowth().trialsBegun == 2);
  const std::vector<double> vNow{double(agent.criticNetwork().weights(0)(0)),
                                 double(agent.criticNetwork().weights(1)(0))};
  agent.act(f.s0);
  const auto r3 = agent.learn(-1.0, f.s1, true, false);
  REQUIRE(double(r3.nextValue) == 0.0);
  REQUIRE(double(r3.delta) == near<Scalar>(-1.0 - dot(vNow, b0)));
  REQUIRE_FALSE(agent.inTrial());
  REQUIRE(agent.counters().trials == 2);
}

TEMPLATE_LIST_TEST_CASE("one step in the conventional order: trace first, then eq. 5",
                        "[learning][actor_critic]", aegsbfn::test::AllConfigs) {
  using Scalar = typename TestType::Scalar;
  Fixture<TestType> f;
  auto agent = f.make(TraceUpdateOrder::BeforeValueUpdate, {{0.4, -0.7}, {-0.2, 0.3}});
  const auto b0 = f.b(f.s0), b1 = f.b(f.s1), b2 = f.b(f.s2);
  agent.beginTrial(f.s0);
  agent.act(f.s0);
  const auto r1 = agent.learn(0.7, f.s1, false, false);
  const double delta1 = 0.7 + 0.9 * dot(f.v, b1) - dot(f.v, b0);
  REQUIRE(double(r1.delta) == near<Scalar>(delta1));
  std::vector<double> v1(2), e1(2);
  for (int i = 0; i < 2; ++i) {
    e1[i] = b0[i];
    v1[i] = f.v[i] + 0.02 * delta1 * e1[i];
    REQUIRE(double(agent.criticNetwork().eligibility()(i, 0)) == near<Scalar>(e1[i]));
    REQUIRE(double(agent.criticNetwork().weights(i)(0)) == near<Scalar>(v1[i]));
  }
  // V(s(t+1)) was refreshed after the update, without a second evaluation
  REQUIRE(double(agent.currentValue()) == near<Scalar>(dot(v1, b1)));

  agent.act(f.s1);
  const auto r2 = agent.learn(0.2, f.s2, false, false);
  const double delta2 = 0.2 + 0.9 * dot(v1, b2) - dot(v1, b1);
  REQUIRE(double(r2.delta) == near<Scalar>(delta2));
  for (int i = 0; i < 2; ++i) {
    const double e2 = 0.54 * e1[i] + b1[i];
    REQUIRE(double(agent.criticNetwork().eligibility()(i, 0)) == near<Scalar>(e2));
    REQUIRE(double(agent.criticNetwork().weights(i)(0)) ==
            near<Scalar>(v1[i] + 0.02 * delta2 * e2));
  }
}

TEST_CASE("after the critic grows, V(s(t+1)) is re-evaluated with the new unit",
          "[learning][actor_critic]") {
  using Agent = ActorCritic<2, 1, NoGrowth, AGsbfnGrowth, ScriptedNoise>;
  auto shape = ShapeMatrix<2>::uniform(2, 1.0);
  Agent::CriticNetwork critic(shape);
  critic.addUnit(Eigen::Vector2d(0.0, 0.0));
  critic.weights(0)(0) = 1.0;
  Agent::ActorNetwork actor(shape);
  actor.addUnit(Eigen::Vector2d(0.0, 0.0));
  AGsbfnGrowth::Params gp;
  gp.allocation.deltaMax = 0.0;
  gp.allocation.aMin = 0.999;
  ActorCriticParams p;
  p.actor.uMax = {1.0};
  Agent agent(p, std::move(actor), std::move(critic), {}, gp, {{{0.5}, {0.5}}}, RandomStream(3));
  const Eigen::Vector2d s0(1.0, 0.5), s1(1.5, -0.5);
  agent.beginTrial(s0);
  agent.act(s0);
  const auto r = agent.learn(1.0, s1, false, false);
  REQUIRE(r.criticGrowth.allocated);
  REQUIRE(agent.criticNetwork().units() == 2);
  REQUIRE(agent.criticNetwork().centre(1) == s0);
  // the cached V(s(t+1)) equals a fresh evaluation with both units
  Agent::CriticNetwork copy = agent.criticNetwork();
  REQUIRE(agent.currentValue() == copy(s1)(0));
  REQUIRE(agent.currentValue() != Approx(r.nextValue));  // renormalized basis
  // and the next step evaluates the actor and reuses the critic evaluation
  agent.act(s1);
  REQUIRE(agent.critic().isCurrent(s1));
}
