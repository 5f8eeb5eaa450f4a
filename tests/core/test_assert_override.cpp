// AEGSBFN_ASSERT can be replaced by the program: defined before the first
// aegsbfn header, the library's invariant checks use the program's macro
// (here one that throws, so the test can watch a stale workspace caught).
#include <stdexcept>
#include <string>

#define AEGSBFN_ASSERT(cond, msg) \
  ((cond) ? static_cast<void>(0) : throw std::logic_error(std::string("override: ") + (msg)))

#include <catch2/catch.hpp>

#include "aegsbfn/network/gaussian_softmax_network.hpp"

TEST_CASE("A program's own AEGSBFN_ASSERT is the one the library uses", "[core][assert]") {
  using Net = aegsbfn::GaussianSoftmaxNetwork<2, 1>;
  Net net(Net::Shape::diagonal(Eigen::Vector2d(1.0, 1.0)));
  REQUIRE(net.addUnit(Eigen::Vector2d(0.0, 0.0)).has_value());
  Net::Workspace ws = net.makeWorkspace();
  net.evaluate(Eigen::Vector2d(0.0, 0.0), ws);
  CHECK_NOTHROW(net.recomputeOutput(ws));
  REQUIRE(net.addUnit(Eigen::Vector2d(3.0, 0.0)).has_value());  // ws is now stale
  CHECK_THROWS_WITH(net.recomputeOutput(ws),
                    Catch::Contains("override: workspace is stale: units changed"));
}
