// Accuracy of the network's exponential kernel (network/detail/shifted_exp.hpp)
// against long double expl, over random and edge arguments <= 0, for the
// scalar entry point and the vectorized block loop (every lane and the tail).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "aegsbfn/network/detail/shifted_exp.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using namespace aegsbfn::detail;
using aegsbfn::test::testSeed;

namespace {

/// |got - exp(x)| in units of the last place of exp(x) rounded to Scalar
/// (subnormal results: in units of the smallest subnormal).
template <class Scalar>
double ulpError(Scalar got, Scalar x) {
  const long double exact = std::exp(static_cast<long double>(x));
  const Scalar rounded = static_cast<Scalar>(exact);
  const long double ulp =
      rounded < std::numeric_limits<Scalar>::min()
          ? static_cast<long double>(std::numeric_limits<Scalar>::denorm_min())
          : std::ldexp(1.0L, std::ilogb(rounded) - std::numeric_limits<Scalar>::digits + 1);
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact) / ulp);
}

/// Random and edge arguments <= 0: uniform over the whole range down to
/// below the underflow to 0, uniform near 0, log-uniform magnitudes down to
/// the smallest subnormal, a dense grid over the switch to std::exp and the
/// subnormal range, and the special values.
template <class Scalar>
std::vector<Scalar> testArguments(RandomStream& rng) {
  constexpr bool isDouble = std::is_same_v<Scalar, double>;
  const double underflow = isDouble ? -746.0 : -104.0;  // exp rounds to 0 below
  const double normalLimit = double(ShiftedExpTraits<Scalar>::kMinArgument);
  std::vector<Scalar> x = {Scalar(0),
                           -Scalar(0),
                           -std::numeric_limits<Scalar>::denorm_min(),
                           -std::numeric_limits<Scalar>::min(),
                           -std::numeric_limits<Scalar>::epsilon(),
                           Scalar(-0.5) * std::log(Scalar(2)),
                           std::nextafter(Scalar(normalLimit), Scalar(0)),
                           Scalar(normalLimit),
                           std::nextafter(Scalar(normalLimit), -std::numeric_limits<Scalar>::max()),
                           Scalar(underflow),
                           Scalar(-1e4),
                           -std::numeric_limits<Scalar>::max(),
                           -std::numeric_limits<Scalar>::infinity()};
  for (double v = normalLimit + 2.0; v >= underflow; v -= 1.0 / 64) x.push_back(Scalar(v));
  for (int k = 1; k < 1000; ++k) x.push_back(-Scalar(k) * std::log(Scalar(2)) / Scalar(2));
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    x.push_back(Scalar(rng.uniform(underflow, 0.0)));
    x.push_back(Scalar(rng.uniform(-1.0, 0.0)));
    const int e = int(rng.below(std::numeric_limits<Scalar>::max_exponent - 1 -
                                std::numeric_limits<Scalar>::min_exponent +
                                std::numeric_limits<Scalar>::digits));
    x.push_back(-std::ldexp(
        Scalar(1) + Scalar(rng.uniform()),
        std::numeric_limits<Scalar>::min_exponent - std::numeric_limits<Scalar>::digits + e));
  }
  x.erase(std::remove_if(x.begin(), x.end(), [](Scalar v) { return !(v <= Scalar(0)); }), x.end());
  return x;
}

/// The bound stated in shifted_exp.hpp and docs/network.md (float and double).
constexpr double kNormalRangeBound = 1.05;

template <class Scalar>
struct ErrorSummary {
  double normal = 0;    // largest error for kMinArgument <= x <= 0
  double belowMin = 0;  // largest error below kMinArgument (std::exp)
};

template <class Scalar>
void record(ErrorSummary<Scalar>& summary, Scalar x, Scalar got) {
  const double err = ulpError(got, x);
  if (x >= ShiftedExpTraits<Scalar>::kMinArgument)
    summary.normal = std::max(summary.normal, err);
  else
    summary.belowMin = std::max(summary.belowMin, err);
}

}  // namespace

TEMPLATE_TEST_CASE("expNonPositive is within about 1 ulp of exp over the whole range",
                   "[network][exp]", float, double) {
  using Scalar = TestType;
  RandomStream rng(testSeed(0x5eed00e1));
  const std::vector<Scalar> x = testArguments<Scalar>(rng);
  ErrorSummary<Scalar> summary;
  std::size_t outsideUnitInterval = 0;
  for (const Scalar v : x) {
    const Scalar got = expNonPositive(v);
    if (!(got >= Scalar(0) && got <= Scalar(1))) {
      if (outsideUnitInterval++ == 0)
        UNSCOPED_INFO("first outside [0, 1]: exp(" << v << ") = " << got);
    }
    record(summary, v, got);
  }
  CHECK(outsideUnitInterval == 0);
  // Printed so that the bound in the docs can be checked against a run.
  std::cout << "[expNonPositive<" << (sizeof(Scalar) == 8 ? "double" : "float") << ">: max error "
            << summary.normal << " ulp on [kMinArgument, 0], " << summary.belowMin
            << " subnormal ulp below, " << x.size() << " arguments]\n";
  CHECK(summary.normal <= kNormalRangeBound);
  CHECK(summary.belowMin <= 1.0);  // std::exp's, counted in subnormal steps
  // Exact where exp is exact or rounds to a limit.
  CHECK(expNonPositive(Scalar(0)) == Scalar(1));
  CHECK(expNonPositive(-Scalar(0)) == Scalar(1));
  CHECK(expNonPositive(-std::numeric_limits<Scalar>::denorm_min()) == Scalar(1));
  CHECK(expNonPositive(-std::numeric_limits<Scalar>::infinity()) == Scalar(0));
  CHECK(expNonPositive(-std::numeric_limits<Scalar>::max()) == Scalar(0));
  CHECK(std::isnan(expNonPositive(std::numeric_limits<Scalar>::quiet_NaN())));
  // Monotone across the switch from the polynomial to std::exp.
  const Scalar limit = ShiftedExpTraits<Scalar>::kMinArgument;
  CHECK(expNonPositive(std::nextafter(limit, -std::numeric_limits<Scalar>::max())) <=
        expNonPositive(limit));
}

TEMPLATE_TEST_CASE(
    "shiftedExpSum is as accurate in every lane and the tail, and sums in lane order",
    "[network][exp]", float, double) {
  using Scalar = TestType;
  RandomStream rng(testSeed(0x5eed00e2));
  const std::vector<Scalar> pool = testArguments<Scalar>(rng);
  const Index block = kShiftedExpBlock<Scalar>;
  const std::vector<Index> sizes = {1, 2, block - 1, block, block + 1, 2 * block + 3, 72, 509};
  ErrorSummary<Scalar> summary;
  for (const Index n : sizes) {
    for (int trial = 0; trial < 200; ++trial) {
      INFO("n = " << n << ", trial " << trial);
      // Values within a few units of each other (the usual case: no
      // std::exp pass) in even trials; the whole pool, with far and
      // infinite arguments, in odd ones.
      const bool far = trial % 2 == 1;
      std::vector<Scalar> x(static_cast<std::size_t>(n));
      for (auto& v : x)
        v = far ? pool[rng.below(pool.size())] - Scalar(3) : Scalar(rng.uniform(-60.0, -3.0));
      const Index top = Index(rng.below(std::uint64_t(n)));
      x[std::size_t(top)] = Scalar(rng.uniform(-2.0, 2.0));  // the largest: the shift
      const Scalar shift = *std::max_element(x.begin(), x.end());
      std::vector<Scalar> out(x.size());
      const Scalar sum = shiftedExpSum(x.data(), shift, out.data(), n);
      for (std::size_t i = 0; i < x.size(); ++i) {
        INFO("i = " << i << ", x - shift = " << x[i] - shift);
        record(summary, Scalar(x[i] - shift), out[i]);
      }
      CHECK(out[std::size_t(top)] == Scalar(1));
      CHECK(sum == sumInLanes(out.data(), n));
      CHECK(sum >= Scalar(1));
    }
  }
  INFO("max error: " << summary.normal << " ulp in the normal range");
  CHECK(summary.normal <= kNormalRangeBound);
  CHECK(summary.belowMin <= 1.0);
}
