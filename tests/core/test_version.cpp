#include <catch2/catch.hpp>

#include <string>

#include "aegsbfn/core/version.hpp"

TEST_CASE("Header version matches the CMake project version", "[core][version]") {
  const std::string fromHeader = std::to_string(aegsbfn::version.major) + "." +
                                 std::to_string(aegsbfn::version.minor) + "." +
                                 std::to_string(aegsbfn::version.patch);
  REQUIRE(fromHeader == AEGSBFN_PROJECT_VERSION);
  REQUIRE(fromHeader == AEGSBFN_VERSION_STRING);
}
