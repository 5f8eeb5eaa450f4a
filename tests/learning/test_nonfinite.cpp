// Reliability rule L5: a non-finite reward, next state or TD error skips the
// update; every weight, trace and growth counter stays bit-identical, and the
// skip is counted.
#include <catch2/catch.hpp>

#include <limits>

#include "aegsbfn/growth/ae_gsbfn.hpp"
#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "learning_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::test::bitIdentical;

namespace {

using Agent = ActorCritic<3, 2, AeGsbfnGrowth, AeGsbfnGrowth, WhiteGaussianNoise>;

Agent makeAgent(std::uint64_t seed) {
  auto shape = ShapeMatrix<3>::uniform(3, 1.0);
  Agent::ActorNetwork actor(shape, 2);
  Agent::CriticNetwork critic(shape);
  RandomStream init(seed, 99);
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d c(init.uniform(-1, 1), init.uniform(-1, 1), init.uniform(-1, 1));
    actor.addUnit(c);
    critic.addUnit(c);
    actor.weights(i) = Eigen::RowVector2d(init.normal(), init.normal());
    critic.weights(i)(0) = init.normal();
  }
  ActorCriticParams p;
  p.actor.uMax = {1.0};
  AeGsbfnGrowth::Params gp;
  gp.allocation.deltaMax = 0.0;  // allocate whenever a state is far from every unit
  return Agent(p, std::move(actor), std::move(critic), gp, gp, {}, RandomStream(seed));
}

struct Snapshot {
  Eigen::MatrixXd actorW, actorE, criticW, criticE, actorXi, criticXi;
  Index actorUnits, criticUnits;
  AeGsbfnGrowth::State actorGrowth, criticGrowth;
  explicit Snapshot(const Agent& a)
      : actorW(a.actorNetwork().weightMatrix()),
        actorE(a.actorNetwork().eligibility()),
        criticW(a.criticNetwork().weightMatrix()),
        criticE(a.criticNetwork().eligibility()),
        actorXi(a.actorNetwork().activationTrace()),
        criticXi(a.criticNetwork().activationTrace()),
        actorUnits(a.actorNetwork().units()),
        criticUnits(a.criticNetwork().units()),
        actorGrowth(a.actorGrowth().state()),
        criticGrowth(a.criticGrowth().state()) {}
  bool same(const Agent& a) const {
    const Snapshot o(a);
    return bitIdentical(actorW, o.actorW) && bitIdentical(actorE, o.actorE) &&
           bitIdentical(criticW, o.criticW) && bitIdentical(criticE, o.criticE) &&
           bitIdentical(actorXi, o.actorXi) && bitIdentical(criticXi, o.criticXi) &&
           actorUnits == o.actorUnits && criticUnits == o.criticUnits &&
           actorGrowth == o.actorGrowth && criticGrowth == o.criticGrowth;
  }
};

}  // namespace

TEST_CASE("a non-finite reward or next state skips the update, weights bit-identical",
          "[learning][reliability][L5]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d s0(0.1, -0.2, 0.3), s1(0.2, -0.1, 0.25);
  struct Case {
    const char* what;
    double reward;
    Eigen::Vector3d next;
  };
  const Case cases[] = {
      {"NaN reward", nan, s1},
      {"+Inf reward", inf, s1},
      {"-Inf reward", -inf, s1},
      {"NaN in the next state", 1.0, Eigen::Vector3d(0.2, nan, 0.25)},
      {"Inf in the next state", 1.0, Eigen::Vector3d(inf, -0.1, 0.25)},
  };
  for (const Case& c : cases) {
    for (bool terminal : {false, true}) {
      INFO(c.what << (terminal ? ", terminal step" : ", ordinary step"));
      Agent agent = makeAgent(5);
      agent.beginTrial(s0);
      agent.act(s0);
      agent.learn(0.5, s1, false, false);  // one real update so that e != 0
      agent.act(s1);
      const Snapshot before(agent);
      const auto r = agent.learn(c.reward, c.next, terminal, false);
      REQUIRE(r.skipped);
      REQUIRE(before.same(agent));
      REQUIRE(agent.counters().skippedUpdates == 1);
      REQUIRE(agent.counters().steps == 2);
      REQUIRE(agent.inTrial() == !terminal);
      if (!terminal) {
        // the trial can go on from a finite state, and learns again
        agent.act(s1);
        const auto ok = agent.learn(0.5, s0, false, false);
        REQUIRE_FALSE(ok.skipped);
        REQUIRE_FALSE(before.same(agent));
      }
    }
  }
}

TEST_CASE("a non-finite TD error from finite inputs skips the update",
          "[learning][reliability][L5]") {
  Agent agent = makeAgent(6);
  // every critic weight at half the largest double: V = w * sum b stays finite
  // whatever the rounding of sum b (~1 +- a few ulp), r + gamma V' - V with
  // r = max overflows
  agent.criticNetwork().weightMatrix().setConstant(std::numeric_limits<double>::max() / 2);
  const Eigen::Vector3d s0(0.1, -0.2, 0.3), s1(0.2, -0.1, 0.25);
  agent.beginTrial(s0);
  REQUIRE(std::isfinite(agent.currentValue()));
  agent.act(s0);
  const Snapshot before(agent);
  const auto r = agent.learn(std::numeric_limits<double>::max(), s1, false, false);
  REQUIRE_FALSE(std::isfinite(r.delta));
  REQUIRE(r.skipped);
  REQUIRE(before.same(agent));
  REQUIRE(agent.counters().skippedUpdates == 1);
}

TEST_CASE("misuse of the step protocol throws", "[learning][actor_critic]") {
  Agent agent = makeAgent(7);
  const Eigen::Vector3d s0(0.1, -0.2, 0.3);
  REQUIRE_THROWS_WITH(agent.act(s0), Catch::Contains("call beginTrial"));
  agent.beginTrial(s0);
  REQUIRE_THROWS_WITH(agent.learn(0.0, s0, false, false), Catch::Contains("call act(s)"));
  REQUIRE_THROWS_WITH(agent.act(Eigen::Vector3d(0.0, std::nan(""), 0.0)),
                      Catch::Contains("expected a finite state"));
  using DynAgent = ActorCritic<Dynamic, Dynamic, AeGsbfnGrowth, AeGsbfnGrowth, WhiteGaussianNoise>;
  auto shape = ShapeMatrix<Dynamic>::uniform(3, 1.0);
  ActorCriticParams p;
  DynAgent dyn(p, DynAgent::ActorNetwork(shape, 2), DynAgent::CriticNetwork(shape), {}, {}, {},
               RandomStream(1));
  REQUIRE_THROWS_WITH(dyn.beginTrial(Eigen::VectorXd::Zero(4)),
                      Catch::Contains("expected a state of 3 entries, got 4x1"));
  dyn.beginTrial(Eigen::VectorXd::Zero(3));
  dyn.act(Eigen::VectorXd::Zero(3));
  REQUIRE_THROWS_WITH(dyn.learn(0.0, Eigen::VectorXd::Zero(2), false, false),
                      Catch::Contains("expected a next state of 3 entries, got 2"));
}
