// The opt-in bound on the actor's weights (GullapalliParams::weightBound B):
// off by default and then exactly eq. 4; on, each update is eq. 4 followed by
// w <- clip(w, -B, B) (with or without the actor trace), so the greedy action
// stays within u_max g(B); bad values are rejected with the parameter named.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "aegsbfn/growth/no_growth.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"

using namespace aegsbfn;

namespace {

template <class Scalar>
using Actor = GullapalliActor<2, 2, NoGrowth, Scalar>;

// Two units at (0, 0) and (1, 0) with M = I, weights {{0.3, -0.1}, {0.2, 0.5}},
// u_max 0.5 for both outputs.
template <class Scalar>
Actor<Scalar> makeActor(double bound, double lambda = 0.0) {
  typename Actor<Scalar>::Network net(ShapeMatrix<2, Scalar>::uniform(2, Scalar(1)), 2);
  net.addUnit(Vector<Scalar, 2>(Scalar(0), Scalar(0)));
  net.addUnit(Vector<Scalar, 2>(Scalar(1), Scalar(0)));
  net.weights(0) << Scalar(0.3), Scalar(-0.1);
  net.weights(1) << Scalar(0.2), Scalar(0.5);
  GullapalliParams p;
  p.uMax = {0.5};
  p.weightBound = bound;
  p.lambda = lambda;
  return Actor<Scalar>(std::move(net), NoGrowth{}, p, 0.9);
}

// b(s) at s = (0.25, 0) by eqs. 8-9: a_i = exp(-|s - c_i|^2 / 2).
double basis0() {
  const double a0 = std::exp(-0.5 * 0.0625), a1 = std::exp(-0.5 * 0.5625);
  return a0 / (a0 + a1);
}

}  // namespace

TEMPLATE_TEST_CASE(
    "actor weight bound: off by default, the update is eq. 4 and may leave any "
    "range",
    "[learning][actor_weight_bound]", float, double) {
  using Scalar = TestType;
  CHECK(GullapalliParams{}.weightBound == 0.0);
  Actor<Scalar> actor = makeActor<Scalar>(0.0);
  const double b0 = basis0(), b1 = 1.0 - b0;
  actor.act(Vector<Scalar, 2>(Scalar(0.25), Scalar(0)), Vector<Scalar, 2>(Scalar(1), Scalar(-1)));
  actor.update(Scalar(100));  // w += 0.1 * 100 * n * b: far past any bound
  const auto& net = actor.network();
  const double tol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;
  CHECK(double(net.weights(0)(0)) == Approx(0.3 + 10.0 * b0).epsilon(tol));
  CHECK(double(net.weights(0)(1)) == Approx(-0.1 - 10.0 * b0).epsilon(tol));
  CHECK(double(net.weights(1)(0)) == Approx(0.2 + 10.0 * b1).epsilon(tol));
  CHECK(double(net.weights(1)(1)) == Approx(0.5 - 10.0 * b1).epsilon(tol));
}

TEMPLATE_TEST_CASE(
    "actor weight bound: each update is eq. 4 then a clip to [-B, B], so the "
    "greedy action stays within u_max g(B)",
    "[learning][actor_weight_bound]", float, double) {
  using Scalar = TestType;
  const double tol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;
  const double b0 = basis0(), b1 = 1.0 - b0;
  const Vector<Scalar, 2> s(Scalar(0.25), Scalar(0));

  SECTION("without the trace") {
    Actor<Scalar> actor = makeActor<Scalar>(1.5);
    // A small update stays inside the bound: exactly eq. 4.
    actor.act(s, Vector<Scalar, 2>(Scalar(0.5), Scalar(-0.5)));
    actor.update(Scalar(2));  // w += 0.1 * 2 * n * b
    const auto& net = actor.network();
    CHECK(double(net.weights(0)(0)) == Approx(0.3 + 0.1 * b0).epsilon(tol));
    CHECK(double(net.weights(1)(1)) == Approx(0.5 - 0.1 * b1).epsilon(tol));
    // A large one is clipped, entry by entry, in both directions.
    actor.act(s, Vector<Scalar, 2>(Scalar(1), Scalar(-1)));
    actor.update(Scalar(100));
    CHECK(net.weights(0)(0) == Scalar(1.5));
    CHECK(net.weights(0)(1) == Scalar(-1.5));
    CHECK(net.weights(1)(0) == Scalar(1.5));
    CHECK(net.weights(1)(1) == Scalar(-1.5));
    // Any state: the greedy output is a convex combination of clipped weights.
    const double uBound = 0.5 * std::tanh(1.5 / 2.0);
    for (double x : {-3.0, 0.0, 0.4, 1.0, 7.0}) {
      const auto u = actor.greedyAction(Vector<Scalar, 2>(Scalar(x), Scalar(0.3)));
      CHECK(std::abs(double(u(0))) <= uBound * (1 + tol));
      CHECK(std::abs(double(u(1))) <= uBound * (1 + tol));
    }
    CHECK(double(actor.greedyAction(s)(0)) == Approx(uBound).epsilon(tol));
  }

  SECTION("with the trace: e as without a bound, only w is clipped") {
    Actor<Scalar> actor = makeActor<Scalar>(1.5, 0.5);
    actor.beginTrial();
    actor.act(s, Vector<Scalar, 2>(Scalar(1), Scalar(-1)));
    actor.update(Scalar(100));
    const auto& net = actor.network();
    CHECK(double(net.eligibility()(0, 0)) == Approx(b0).epsilon(tol));
    CHECK(double(net.eligibility()(1, 1)) == Approx(-b1).epsilon(tol));
    CHECK(net.weights(0)(0) == Scalar(1.5));
    CHECK(net.weights(1)(1) == Scalar(-1.5));
  }
}

TEST_CASE("actor weight bound: a negative, NaN or infinite bound is refused, naming it",
          "[learning][actor_weight_bound]") {
  for (double bad :
       {-0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    INFO(bad);
    try {
      (void)makeActor<double>(bad);
      FAIL("accepted weightBound " << bad);
    } catch (const std::invalid_argument& e) {
      CHECK_THAT(e.what(), Catch::Contains("weightBound must be finite and >= 0"));
    }
  }
}
