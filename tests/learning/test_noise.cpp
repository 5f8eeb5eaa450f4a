// The noise policies: statistics of their draws against the formulas, the
// value scaling of Doya 2000, the low-pass filter's stationary deviation and
// correlation, trial reset and state round trip.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/no_noise.hpp"
#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "test_types.hpp"

using namespace aegsbfn;

namespace {
struct Moments {
  double mean = 0, var = 0, lag1 = 0;
};
template <class Noise>
Moments moments(Noise& noise, RandomStream& rng, double value, int n) {
  noise.beginTrial(2);
  Eigen::Vector2d x, prev = Eigen::Vector2d::Zero();
  double s = 0, ss = 0, sp = 0;
  for (int k = 0; k < n; ++k) {
    noise.sample(rng, value, x);
    s += x(0);
    ss += x(0) * x(0);
    sp += x(0) * prev(0);
    prev = x;
  }
  Moments m;
  m.mean = s / n;
  m.var = ss / n - m.mean * m.mean;
  m.lag1 = (sp / n) / (ss / n);
  return m;
}
}  // namespace

TEST_CASE("WhiteGaussianNoise draws N(0, sigma^2), uncorrelated", "[learning][noise]") {
  RandomStream rng(aegsbfn::test::testSeed(11));
  WhiteGaussianNoise noise({0.7});
  const auto m = moments(noise, rng, 0.0, 200000);
  REQUIRE(m.mean == Approx(0.0).margin(0.01));
  REQUIRE(std::sqrt(m.var) == Approx(0.7).epsilon(0.01));
  REQUIRE(m.lag1 == Approx(0.0).margin(0.01));
}

TEST_CASE("ValueScaledNoise: sigma0 * min(1, max(0, (V1 - V)/(V1 - V0)))", "[learning][noise]") {
  ValueScaledNoise noise({0.8, -2.0, 3.0});
  REQUIRE(noise.sigma(-10.0) == 0.8);
  REQUIRE(noise.sigma(-2.0) == 0.8);
  REQUIRE(noise.sigma(0.5) == Approx(0.8 * 2.5 / 5.0));
  REQUIRE(noise.sigma(3.0) == 0.0);
  REQUIRE(noise.sigma(7.0) == 0.0);
  REQUIRE(noise.sigma(std::numeric_limits<double>::quiet_NaN()) == 0.8);
  RandomStream rng(aegsbfn::test::testSeed(12));
  const auto m = moments(noise, rng, 0.5, 200000);
  REQUIRE(std::sqrt(m.var) == Approx(0.4).epsilon(0.01));
  // above V1 the draw is exactly zero but the stream still advances
  RandomStream a(1), b(1);
  Eigen::Vector2d x;
  noise.sample(a, 5.0, x);
  REQUIRE(x.isZero(0));
  b.normal();
  b.normal();
  REQUIRE(a == b);
}

TEST_CASE("LowPassNoise is an OU process with stationary sigma and lag-1 correlation exp(-dt/tau)",
          "[learning][noise]") {
  LowPassNoise noise({0.6, 0.1}, 0.01);
  REQUIRE(noise.decay() == Approx(std::exp(-0.1)));
  RandomStream rng(aegsbfn::test::testSeed(13));
  const auto m = moments(noise, rng, 0.0, 400000);
  REQUIRE(std::sqrt(m.var) == Approx(0.6).epsilon(0.03));
  REQUIRE(m.lag1 == Approx(std::exp(-0.1)).epsilon(0.01));

  // the filter is the state: a restored copy continues identically
  const LowPassNoise::State saved = noise.state();
  REQUIRE(saved.filter.size() == 2);
  REQUIRE_FALSE(saved.filter.isZero(0));
  LowPassNoise other({0.6, 0.1}, 0.01);
  other.restore(saved);
  RandomStream r1(4), r2(4);
  Eigen::Vector2d x1, x2;
  noise.sample(r1, 0.0, x1);
  other.sample(r2, 0.0, x2);
  REQUIRE(x1 == x2);
  // a trial starts from zero
  noise.beginTrial(2);
  REQUIRE(noise.state().filter.isZero(0));
  LowPassNoise::State bad{Eigen::VectorXd::Constant(2, std::nan(""))};
  REQUIRE_THROWS_WITH(other.restore(bad), Catch::Contains("LowPassNoise::restore"));
}

TEST_CASE("NoNoise gives zeros and draws nothing", "[learning][noise]") {
  NoNoise noise;
  RandomStream rng(3), untouched(3);
  Eigen::Vector3f x = Eigen::Vector3f::Ones();
  noise.sample(rng, 1.0, x);
  REQUIRE(x.isZero(0));
  REQUIRE(rng == untouched);
}

TEST_CASE("noise parameters are validated with every problem in one message", "[learning][noise]") {
  REQUIRE_THROWS_WITH(WhiteGaussianNoise({-1.0}),
                      "WhiteGaussianNoise::Params: sigma must be finite and >= 0, got -1");
  REQUIRE_THROWS_WITH(ValueScaledNoise({-0.5, 1.0, 1.0}),
                      "ValueScaledNoise::Params: sigma0 must be finite and >= 0, got -0.5; v1 "
                      "must be > v0, got v0 = 1 and v1 = 1");
  REQUIRE_THROWS_WITH(LowPassNoise({0.5, 0.0}, -0.01),
                      "LowPassNoise::Params: tau must be finite and > 0, got 0; dt must be "
                      "finite and > 0, got -0.01");
}
