// S17: with the project's own flags, NaN parsed at run time is detected.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "aegsbfn/core/config.hpp"

TEST_CASE("NaN and Inf read at run time are detected with the project's flags", "[core][S17]") {
  volatile double nan = std::stod(std::string("nan"));
  volatile double inf = std::stod(std::string("inf"));
  REQUIRE(std::isnan(nan));
  REQUIRE(std::isinf(inf));
  REQUIRE_FALSE(std::isfinite(nan));
}
