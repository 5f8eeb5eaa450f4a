#include <catch2/catch.hpp>

#include "aegsbfn/core/dimension.hpp"

using aegsbfn::Dimension;
using aegsbfn::Dynamic;

TEST_CASE("Fixed Dimension costs nothing and checks a runtime size", "[core][dimension]") {
  static_assert(sizeof(Dimension<8>) == 1, "a fixed dimension stores nothing");
  STATIC_REQUIRE(Dimension<8>::value() == 8);
  REQUIRE_NOTHROW(Dimension<8>(8, "state dimension"));
  REQUIRE_THROWS_WITH(Dimension<8>(7, "state dimension"), "state dimension: expected 8, got 7");
}

TEST_CASE("Dynamic Dimension stores and validates its size", "[core][dimension]") {
  Dimension<Dynamic> d(5, "state dimension");
  REQUIRE(d.value() == 5);
  REQUIRE_THROWS_WITH(Dimension<Dynamic>(0, "action dimension"),
                      "action dimension: expected a positive size, got 0");
  REQUIRE_THROWS_AS(Dimension<Dynamic>(-3, "x"), std::invalid_argument);
}

TEST_CASE("ProblemList reports every problem in one message", "[core][error]") {
  aegsbfn::ProblemList problems("Params");
  problems.requirePositive("alpha", -1.0);
  problems.requireInRange("gamma", 1.5, 0.0, 1.0);
  problems.requireFinite("beta", std::numeric_limits<double>::quiet_NaN());
  REQUIRE_FALSE(problems.empty());
  REQUIRE_THROWS_WITH(problems.throwIfAny(),
                      Catch::Contains("alpha must be finite and > 0, got -1") &&
                          Catch::Contains("gamma must be in [0, 1], got 1.5") &&
                          Catch::Contains("beta must be finite"));
  aegsbfn::ProblemList fine("Params");
  fine.requirePositive("alpha", 0.1);
  REQUIRE_NOTHROW(fine.throwIfAny());
}
