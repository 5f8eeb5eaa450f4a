#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "aegsbfn/core/random.hpp"
#include "test_types.hpp"

using aegsbfn::RandomStream;

TEST_CASE("RandomStream is deterministic per seed and differs across seeds", "[core][random]") {
  RandomStream a(42), b(42), c(43);
  std::vector<std::uint64_t> xa, xb, xc;
  for (int i = 0; i < 100; ++i) {
    xa.push_back(a());
    xb.push_back(b());
    xc.push_back(c());
  }
  REQUIRE(xa == xb);
  REQUIRE(xa != xc);
}

TEST_CASE("split() gives independent streams without advancing the parent", "[core][random]") {
  RandomStream root(7);
  const auto before = root.state();
  RandomStream s1 = root.split(1), s2 = root.split(2), s1again = root.split(1);
  REQUIRE(root.state() == before);
  REQUIRE(s1 == s1again);
  std::set<std::uint64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    seen.insert(s1());
    seen.insert(s2());
    seen.insert(root());
  }
  REQUIRE(seen.size() == 3000);  // no overlap between the three streams' outputs
}

TEST_CASE("uniform and normal have the right moments", "[core][random]") {
  RandomStream rng(aegsbfn::test::testSeed(2024));
  const int n = 200000;
  double su = 0, suu = 0, sn = 0, snn = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    su += u;
    suu += u * u;
    const double z = rng.normal();
    REQUIRE(std::isfinite(z));
    sn += z;
    snn += z * z;
  }
  // 6-sigma bands for the sample moments.
  CHECK(std::abs(su / n - 0.5) < 6 * std::sqrt(1.0 / 12 / n));
  CHECK(std::abs(suu / n - 1.0 / 3) < 6 * std::sqrt(4.0 / 45 / n));
  CHECK(std::abs(sn / n) < 6 / std::sqrt(double(n)));
  CHECK(std::abs(snn / n - 1.0) < 6 * std::sqrt(2.0 / n));
}

TEST_CASE("below(n) stays in range and covers it", "[core][random]") {
  RandomStream rng(aegsbfn::test::testSeed(5));
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto k = rng.below(7);
    REQUIRE(k < 7);
    ++counts[k];
  }
  for (int c : counts) CHECK(std::abs(c - 10000) < 600);
}

TEST_CASE("state round trip restores the sequence, zero state is refused", "[core][random]") {
  RandomStream a(99);
  for (int i = 0; i < 10; ++i) a();
  const auto saved = a.state();
  const auto next = a();
  RandomStream b(1);
  REQUIRE(b.setState(saved));
  REQUIRE(b() == next);
  RandomStream::State zero{};
  REQUIRE_FALSE(b.setState(zero));
}
