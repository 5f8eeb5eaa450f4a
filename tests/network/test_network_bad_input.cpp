// Boundary checks of GaussianSoftmaxNetwork: each throws
// std::invalid_argument naming what was expected and what came.
#include <catch2/catch.hpp>

#include <limits>

#include "network_test_support.hpp"

using namespace aegsbfn;
using Catch::Matchers::Message;

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("a Dynamic network rejects a state of the wrong size", "[network][bad-input]") {
  GaussianSoftmaxNetwork<Dynamic, 2> net(ShapeMatrix<Dynamic>::uniform(5, 1.0));
  auto ws = net.makeWorkspace();
  REQUIRE_THROWS_MATCHES(
      net.evaluate(Eigen::VectorXd::Zero(4), ws), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::evaluate: expected a state of 5 entries, got 4x1"));
  REQUIRE_THROWS_MATCHES(
      net.addUnit(Eigen::VectorXd::Zero(6)), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::addUnit: expected a state of 5 entries, got 6x1"));
  REQUIRE_THROWS_MATCHES(
      net.evaluate(Eigen::MatrixXd::Zero(5, 2), ws), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::evaluate: expected a state of 5 entries, got 5x2"));
  // A fixed network given a dynamic vector checks it as well.
  GaussianSoftmaxNetwork<3, 2> fixed(ShapeMatrix<3>::uniform(3, 1.0));
  auto fws = fixed.makeWorkspace();
  REQUIRE_THROWS_MATCHES(
      fixed.evaluate(Eigen::VectorXd::Zero(2), fws), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::evaluate: expected a state of 3 entries, got 2x1"));
}

TEST_CASE("NaN and Inf states are rejected by evaluate and addUnit", "[network][bad-input]") {
  GaussianSoftmaxNetwork<3, 1> net(ShapeMatrix<3>::uniform(3, 1.0));
  net.addUnit(Eigen::Vector3d::Zero());
  auto ws = net.makeWorkspace();
  REQUIRE_THROWS_MATCHES(
      net.evaluate(Eigen::Vector3d(0, kNan, 0), ws), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::evaluate: expected a finite state, got nan at entry 1"));
  REQUIRE_THROWS_MATCHES(
      net.evaluate(Eigen::Vector3d(0, 0, -kInf), ws), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::evaluate: expected a finite state, got -inf at entry 2"));
  REQUIRE_THROWS_MATCHES(
      net.addUnit(Eigen::Vector3d(kInf, 0, 0)), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::addUnit: expected a finite state, got inf at entry 0"));
  REQUIRE_THROWS_MATCHES(
      net.addUnit(Eigen::Vector3d(0, 0, kNan)), std::invalid_argument,
      Message("GaussianSoftmaxNetwork::addUnit: expected a finite state, got nan at entry 2"));
  CHECK(net.units() == 1);  // nothing was added
  GaussianSoftmaxNetwork<2, 1, float> fnet(ShapeMatrix<2, float>::uniform(2, 1.0f));
  REQUIRE_THROWS_MATCHES(
      fnet.addUnit(Eigen::Vector2f(0, std::numeric_limits<float>::quiet_NaN())),
      std::invalid_argument,
      Message("GaussianSoftmaxNetwork::addUnit: expected a finite state, got nan at entry 1"));
}

TEST_CASE("the output dimension must match a fixed OutDim", "[network][bad-input]") {
  REQUIRE_THROWS_MATCHES((GaussianSoftmaxNetwork<2, 3>(ShapeMatrix<2>::uniform(2, 1.0), 2)),
                         std::invalid_argument,
                         Message("GaussianSoftmaxNetwork output dimension: expected 3, got 2"));
  REQUIRE_THROWS_MATCHES(
      (GaussianSoftmaxNetwork<2, Dynamic>(ShapeMatrix<2>::uniform(2, 1.0))), std::invalid_argument,
      Message("GaussianSoftmaxNetwork output dimension: expected a positive size, got 0"));
}

TEST_CASE("bad network params are all reported in one message", "[network][bad-input]") {
  using Net = GaussianSoftmaxNetwork<2, 1>;
  REQUIRE_THROWS_MATCHES(Net(ShapeMatrix<2>::uniform(2, 1.0), 1, {.maxUnits = 0}),
                         std::invalid_argument,
                         Message("GaussianSoftmaxNetwork::Params: maxUnits must be > 0, got 0"));
  REQUIRE_THROWS_MATCHES(
      Net(ShapeMatrix<2>::uniform(2, 1.0), 1, {.maxUnits = -1, .initialCapacity = -4}),
      std::invalid_argument,
      Message("GaussianSoftmaxNetwork::Params: maxUnits must be > 0, got -1; "
              "initialCapacity must be >= 0, got -4"));
}

TEST_CASE("a unit index out of range is rejected", "[network][bad-input]") {
  GaussianSoftmaxNetwork<2, 1> net(ShapeMatrix<2>::uniform(2, 1.0));
  for (int i = 0; i < 3; ++i) net.addUnit(Eigen::Vector2d(i, 0));
  const char* message = "GaussianSoftmaxNetwork: unit index 3 out of range [0, 3)";
  REQUIRE_THROWS_MATCHES(net.centre(3), std::invalid_argument, Message(message));
  REQUIRE_THROWS_MATCHES(net.weights(3), std::invalid_argument, Message(message));
  REQUIRE_THROWS_MATCHES(net.unitId(3), std::invalid_argument, Message(message));
  REQUIRE_THROWS_MATCHES(net.removeUnit(3), std::invalid_argument, Message(message));
  REQUIRE_THROWS_MATCHES(net.setUnitId(3, 9), std::invalid_argument, Message(message));
  REQUIRE_THROWS_MATCHES(net.removeUnit(-1), std::invalid_argument,
                         Message("GaussianSoftmaxNetwork: unit index -1 out of range [0, 3)"));
  REQUIRE_THROWS_MATCHES(
      net.restoreCounters(2, 0), std::invalid_argument,
      Message(
          "GaussianSoftmaxNetwork::restoreCounters: next unit id 2 is not above existing id 2"));
  CHECK(net.units() == 3);
}
