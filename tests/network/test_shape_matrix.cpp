// ShapeMatrix: construction, the product M x, and its boundary checks.
#include <catch2/catch.hpp>

#include <limits>

#include "network_test_support.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;
using Catch::Matchers::Message;

TEMPLATE_LIST_TEST_CASE("ShapeMatrix applies diagonal and full M exactly as M x",
                        "[network][shape]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Shape = ShapeMatrix<TestType::StateDim, Scalar>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0101));
  const VectorX<Scalar> entries = randomVector<Scalar>(rng, n, 0.5, 2.0);
  const Shape d = Shape::diagonal(entries);
  CHECK(d.dim() == n);
  CHECK(d.isDiagonal());
  CHECK(MatrixX<Scalar>(d.matrix()) == MatrixX<Scalar>(entries.asDiagonal()));
  CHECK(VectorX<Scalar>(d.diagonalEntries()) == entries);

  const VectorX<Scalar> x = randomVector<Scalar>(rng, n, -3.0, 3.0);
  typename Shape::StateVector out(n);
  d.apply(x, out);
  CHECK(VectorX<Scalar>(out) == VectorX<Scalar>(entries.cwiseProduct(x)));

  const Shape f = randomShape<TestType::StateDim, Scalar>(rng, n, true);
  CHECK(f.isDiagonal() == (n == 1));
  f.apply(x, out);
  const VectorX<Scalar> expected = MatrixX<Scalar>(f.matrix()) * x;
  for (Index k = 0; k < n; ++k)
    CHECK(std::abs(double(out(k)) - double(expected(k))) <=
          Tolerance<Scalar>::relative * (1 + std::abs(double(expected(k)))));

  // A full M that happens to be diagonal is recognized as such.
  const Shape fd = Shape::full(MatrixX<Scalar>(entries.asDiagonal()));
  CHECK(fd.isDiagonal());
  CHECK(VectorX<Scalar>(fd.diagonalEntries()) == entries);

  const Shape u = Shape::uniform(n, Scalar(0.25));
  CHECK((u.diagonalEntries().array() == Scalar(0.25)).all());
}

TEST_CASE("ShapeMatrix rejects bad diagonals with a message naming the problem",
          "[network][shape][bad-input]") {
  using Shape8 = ShapeMatrix<8>;
  REQUIRE_THROWS_MATCHES(Shape8::diagonal(Eigen::VectorXd::Ones(7)), std::invalid_argument,
                         Message("ShapeMatrix: expected 8 diagonal entries, got 7"));
  REQUIRE_THROWS_MATCHES(Shape8::uniform(9, 1.0), std::invalid_argument,
                         Message("ShapeMatrix: expected 8 diagonal entries, got 9"));
  REQUIRE_THROWS_MATCHES(ShapeMatrix<Dynamic>::diagonal(Eigen::VectorXd(0)), std::invalid_argument,
                         Message("ShapeMatrix: expected at least 1 diagonal entries, got 0"));
  Eigen::VectorXd bad = Eigen::VectorXd::Ones(8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::pair<double, const char*> cases[] = {
      {nan, "ShapeMatrix: diagonal entry 3 must be finite and > 0, got nan"},
      {inf, "ShapeMatrix: diagonal entry 3 must be finite and > 0, got inf"},
      {-inf, "ShapeMatrix: diagonal entry 3 must be finite and > 0, got -inf"},
      {0.0, "ShapeMatrix: diagonal entry 3 must be finite and > 0, got 0"},
      {-0.5, "ShapeMatrix: diagonal entry 3 must be finite and > 0, got -0.5"}};
  for (const auto& [value, message] : cases) {
    bad(3) = value;
    REQUIRE_THROWS_MATCHES(Shape8::diagonal(bad), std::invalid_argument, Message(message));
    REQUIRE_THROWS_MATCHES(ShapeMatrix<Dynamic>::diagonal(bad), std::invalid_argument,
                           Message(message));
  }
  REQUIRE_THROWS_MATCHES((ShapeMatrix<2, float>::uniform(2, -1.0f)), std::invalid_argument,
                         Message("ShapeMatrix: diagonal entry 0 must be finite and > 0, got -1"));
}

TEST_CASE("ShapeMatrix rejects non-square, non-finite and singular full matrices",
          "[network][shape][bad-input]") {
  REQUIRE_THROWS_MATCHES(ShapeMatrix<Dynamic>::full(Eigen::MatrixXd::Identity(2, 3)),
                         std::invalid_argument,
                         Message("ShapeMatrix: expected a square matrix, got 2x3"));
  REQUIRE_THROWS_MATCHES(ShapeMatrix<3>::full(Eigen::MatrixXd::Identity(2, 2)),
                         std::invalid_argument, Message("ShapeMatrix: expected 3 rows, got 2"));
  Eigen::Matrix2d m = Eigen::Matrix2d::Identity();
  m(0, 1) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_MATCHES(ShapeMatrix<2>::full(m), std::invalid_argument,
                         Message("ShapeMatrix: expected finite entries, got a NaN or Inf"));
  m(0, 1) = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_MATCHES(ShapeMatrix<2>::full(m), std::invalid_argument,
                         Message("ShapeMatrix: expected finite entries, got a NaN or Inf"));
  m << 1, 2, 2, 4;  // rank 1: the direction (2, -1) would have infinite width
  REQUIRE_THROWS_MATCHES(ShapeMatrix<2>::full(m), std::invalid_argument,
                         Message("ShapeMatrix: expected an invertible matrix, got rank 1 of 2"));
  REQUIRE_THROWS_MATCHES(ShapeMatrix<Dynamic>::full(Eigen::MatrixXd::Zero(3, 3)),
                         std::invalid_argument,
                         Message("ShapeMatrix: expected an invertible matrix, got rank 0 of 3"));
}
