// The unit table: adding and removing units keeps every per-unit array
// consistent (property test against a shadow map), ids stay unique, the unit
// cap refuses and counts.
#include <catch2/catch.hpp>

#include <map>
#include <set>

#include "network_test_support.hpp"

using namespace aegsbfn;
using namespace aegsbfn::test;

namespace {

template <class Scalar>
struct ShadowUnit {
  VectorX<Scalar> centre;
  VectorX<Scalar> weights;
  VectorX<Scalar> eligibility;
  Scalar xi;
  std::int64_t age;
};

template <class Net, class Scalar>
void compareWithShadow(const Net& net, const std::map<std::uint64_t, ShadowUnit<Scalar>>& shadow) {
  REQUIRE(net.units() == Index(shadow.size()));
  REQUIRE(net.capacity() >= net.units());
  std::set<std::uint64_t> seen;
  for (Index i = 0; i < net.units(); ++i) {
    const std::uint64_t id = net.unitId(i);
    INFO("unit " << i << ", id " << id);
    REQUIRE(seen.insert(id).second);
    REQUIRE(id < net.nextUnitId());
    const auto it = shadow.find(id);
    REQUIRE(it != shadow.end());
    CHECK(VectorX<Scalar>(net.centre(i)) == it->second.centre);
    CHECK(VectorX<Scalar>(net.weights(i).transpose()) == it->second.weights);
    CHECK(VectorX<Scalar>(net.eligibility().row(i).transpose()) == it->second.eligibility);
    CHECK(net.activationTrace()(i) == it->second.xi);
    CHECK(net.unitAgeSteps()(i) == it->second.age);
  }
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("random add/remove sequences keep every per-unit array consistent",
                        "[network][units][property]", AllConfigs) {
  using Scalar = typename TestType::Scalar;
  using Net = NetworkFor<TestType>;
  const Index n = TestType::runtimeStateDim;
  RandomStream rng(testSeed(0x5eed0201));
  typename Net::Params params;
  params.initialCapacity = 2;  // force several reallocations
  params.maxUnits = 60;
  Net net(randomShape<TestType::StateDim, Scalar>(rng, n, rng.below(2) == 1), kOutDim, params);
  std::map<std::uint64_t, ShadowUnit<Scalar>> shadow;
  auto ws = net.makeWorkspace();
  std::uint64_t refusals = 0;
  for (int op = 0; op < 400; ++op) {
    INFO("operation " << op);
    const std::uint64_t kind = rng.below(10);
    if (kind < 5) {  // add, and give the unit some learning state
      const VectorX<Scalar> c = randomVector<Scalar>(rng, n, -1.0, 1.0);
      const std::uint64_t id = net.nextUnitId();
      const auto index = net.addUnit(c);
      if (shadow.size() == std::size_t(params.maxUnits)) {
        REQUIRE_FALSE(index.has_value());
        ++refusals;
      } else {
        REQUIRE(index.has_value());
        REQUIRE(*index == net.units() - 1);
        REQUIRE(net.unitId(*index) == id);
        // A new unit starts with zero weights, traces and age.
        CHECK(net.weights(*index).isZero(0));
        CHECK(net.eligibility().row(*index).isZero(0));
        CHECK(net.activationTrace()(*index) == Scalar(0));
        CHECK(net.unitAgeSteps()(*index) == 0);
        ShadowUnit<Scalar> u{c, randomVector<Scalar>(rng, kOutDim, -1, 1),
                             randomVector<Scalar>(rng, kOutDim, -1, 1), Scalar(rng.uniform(0, 9)),
                             std::int64_t(rng.below(1000))};
        net.weights(*index) = u.weights.transpose();
        net.eligibility().row(*index) = u.eligibility.transpose();
        net.activationTrace()(*index) = u.xi;
        net.unitAgeSteps()(*index) = u.age;
        shadow.emplace(id, u);
      }
    } else if (kind < 9 && net.units() > 0) {  // remove a random unit
      const Index i = Index(rng.below(std::uint64_t(net.units())));
      shadow.erase(net.unitId(i));
      net.removeUnit(i);
    } else if (net.units() > 0) {  // mutate one unit's learning state in place
      const Index i = Index(rng.below(std::uint64_t(net.units())));
      auto& u = shadow.at(net.unitId(i));
      u.weights(0) += Scalar(1);
      u.xi += Scalar(0.5);
      u.age += 3;
      net.weights(i)(0) += Scalar(1);
      net.activationTrace()(i) += Scalar(0.5);
      net.unitAgeSteps()(i) += 3;
    }
    compareWithShadow(net, shadow);
    CHECK(net.refusedAllocations() == refusals);
    // The pre-scaled centres moved with their units: evaluate still agrees
    // with the oracle, which uses only centre(i) and M.
    const VectorX<Scalar> s = randomVector<Scalar>(rng, n, -1.0, 1.0);
    net.evaluate(s, ws);
    const Oracle o = oracle(net, s);
    REQUIRE(ws.units() == net.units());
    for (Index i = 0; i < net.units(); ++i)
      CHECK(std::abs(double(ws.logActivations()(i)) - double(o.logA[i])) <=
            Tolerance<Scalar>::relative * double(o.logScale[i]));
  }
}

TEST_CASE("the unit cap refuses allocations and counts every refusal", "[network][units]") {
  GaussianSoftmaxNetwork<2, 1> net(ShapeMatrix<2>::uniform(2, 1.0), 1, {.maxUnits = 3});
  for (int i = 0; i < 3; ++i) REQUIRE(net.addUnit(Eigen::Vector2d(i, 0)) == Index(i));
  const auto generation = net.generation();
  CHECK_FALSE(net.addUnit(Eigen::Vector2d(5, 5)).has_value());
  CHECK_FALSE(net.addUnit(Eigen::Vector2d(6, 6)).has_value());
  CHECK(net.units() == 3);
  CHECK(net.refusedAllocations() == 2);
  CHECK(net.generation() == generation);  // a refusal does not change the unit set
  net.removeUnit(0);
  CHECK(net.addUnit(Eigen::Vector2d(7, 7)) == Index(2));
  CHECK(net.refusedAllocations() == 2);
}

TEST_CASE("ids are unique across removal, clear keeps capacity, counters restore",
          "[network][units]") {
  GaussianSoftmaxNetwork<1, 1> net(ShapeMatrix<1>::uniform(1, 1.0));
  for (int i = 0; i < 5; ++i) net.addUnit(Eigen::Matrix<double, 1, 1>(double(i)));
  net.removeUnit(1);  // unit 4 moves into slot 1
  CHECK(net.unitId(1) == 4);
  CHECK(net.centre(1)(0) == 4.0);
  CHECK(net.addUnit(Eigen::Matrix<double, 1, 1>(9.0)) == Index(4));
  CHECK(net.unitId(4) == 5);
  const Index capacity = net.capacity();
  const auto generation = net.generation();
  net.clear();
  CHECK(net.empty());
  CHECK(net.capacity() == capacity);
  CHECK(net.generation() > generation);
  net.restoreCounters(42, 7);
  CHECK(net.nextUnitId() == 42);
  CHECK(net.refusedAllocations() == 7);
  net.addUnit(Eigen::Matrix<double, 1, 1>(0.0));
  CHECK(net.unitId(0) == 42);
  net.setUnitId(0, 100);
  CHECK(net.unitId(0) == 100);
}

TEST_CASE("a stale workspace is detectable by its generation", "[network][units]") {
  GaussianSoftmaxNetwork<2, 1> net(ShapeMatrix<2>::uniform(2, 1.0));
  net.addUnit(Eigen::Vector2d(0, 0));
  auto ws = net.makeWorkspace();
  net.evaluate(Eigen::Vector2d(0, 0), ws);
  CHECK(ws.generation() == net.generation());
  net.addUnit(Eigen::Vector2d(1, 0));
  CHECK(ws.generation() != net.generation());
  net.evaluate(Eigen::Vector2d(0, 0), ws);  // the workspace grows as needed
  CHECK(ws.units() == 2);
  CHECK(ws.generation() == net.generation());
}
