#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "aegsbfn/io/network_checkpoint.hpp"
#include "io_test_support.hpp"
#include "test_types.hpp"

using namespace aegsbfn;
using aegsbfn::io::CheckpointError;

namespace {

template <class Config>
using NetOf = GaussianSoftmaxNetwork<Config::StateDim, 3, typename Config::Scalar>;

/// Bytes of the network's complete observable state (its own checkpoint core).
template <class Net>
std::vector<std::uint8_t> core(const Net& net) {
  return io::checkpointCore(io::encodeNetworkCheckpoint(net, {5, 600}));
}

/// Re-frames a valid checkpoint: new minor version, extra bytes appended to
/// the header, and a fresh CRC (what a newer writer of the same major emits).
std::vector<std::uint8_t> reframe(std::vector<std::uint8_t> bytes, std::uint16_t minor,
                                  const std::vector<std::uint8_t>& extraHeader) {
  io::ByteReader r(bytes, "mem");
  r.raw("", 16);
  const std::uint32_t h = r.u32("");
  const std::uint64_t p = r.u64("");
  const std::size_t headerEnd = io::preambleSize + h;
  std::vector<std::uint8_t> out(bytes.begin(), bytes.begin() + std::ptrdiff_t(headerEnd));
  out.insert(out.end(), extraHeader.begin(), extraHeader.end());
  out.insert(out.end(), bytes.begin() + std::ptrdiff_t(headerEnd),
             bytes.begin() + std::ptrdiff_t(headerEnd + p));
  io::ByteWriter w;
  w.raw(out);
  w.patchU32(16, h + std::uint32_t(extraHeader.size()));
  out = w.take();
  out[10] = std::uint8_t(minor);
  out[11] = std::uint8_t(minor >> 8);
  io::ByteWriter tail;
  tail.u32(io::crc32(out));
  tail.raw(std::span(bytes).subspan(headerEnd + p + 4));
  out.insert(out.end(), tail.bytes().begin(), tail.bytes().end());
  return out;
}

/// Replaces the NETW section and re-encodes (valid CRC), to test validation.
std::vector<std::uint8_t> withSection(const std::vector<std::uint8_t>& bytes,
                                      const std::vector<std::uint8_t>& section) {
  io::Checkpoint c = io::decodeCheckpoint(bytes, "mem");
  c.sections.at(0).bytes = section;
  return io::encodeCheckpoint(c);
}

template <class T>
void patch(std::vector<std::uint8_t>& b, std::size_t at, T value) {
  io::ByteWriter w;
  if constexpr (sizeof(T) == 8)
    w.u64(std::bit_cast<std::uint64_t>(value));
  else
    w.u32(std::bit_cast<std::uint32_t>(value));
  std::copy(w.bytes().begin(), w.bytes().end(), b.begin() + std::ptrdiff_t(at));
}

}  // namespace

TEMPLATE_LIST_TEST_CASE("network checkpoint round trip is bit-identical", "[io][network]",
                        test::AllConfigs) {
  using Net = NetOf<TestType>;
  using Scalar = typename TestType::Scalar;
  const std::uint64_t seed = test::testSeed(11);
  const Index n = TestType::runtimeStateDim;
  const Net original = test::makeRandomNetwork<Net>(n, 3, 12, seed);
  const std::vector<std::uint8_t> bytes = io::encodeNetworkCheckpoint(original, {5, 600, 2.5});
  const Net loaded = io::decodeNetworkCheckpoint<Net>(bytes, "mem");

  // save -> load -> save gives the same bytes.
  CHECK(core(loaded) == io::checkpointCore(bytes));
  REQUIRE(loaded.units() == original.units());
  CHECK(loaded.nextUnitId() == original.nextUnitId());
  CHECK(loaded.refusedAllocations() == original.refusedAllocations());
  for (Index i = 0; i < loaded.units(); ++i) {
    CHECK(loaded.unitId(i) == original.unitId(i));
    CHECK(loaded.unitAgeSteps()(i) == original.unitAgeSteps()(i));
  }

  // Outputs, bases and log activations are equal bit for bit on 100 seeded states.
  RandomStream rng(seed + 1);
  auto wa = original.makeWorkspace();
  auto wb = loaded.makeWorkspace();
  typename Net::StateVector s(n);
  int mismatches = 0;
  for (int k = 0; k < 100; ++k) {
    for (Index d = 0; d < n; ++d) s(d) = Scalar(rng.uniform(-1.5, 1.5));
    original.evaluate(s, wa);
    loaded.evaluate(s, wb);
    if (std::memcmp(wa.output().data(), wb.output().data(), sizeof(Scalar) * 3) != 0 ||
        !(wa.basis().array() == wb.basis().array()).all() ||
        !(wa.logActivations().array() == wb.logActivations().array()).all())
      ++mismatches;
  }
  CHECK(mismatches == 0);

  const io::Checkpoint c = io::decodeCheckpoint(bytes, "mem");
  CHECK(c.header.algorithm == "gsbfn-network");
  CHECK(c.header.stateDim == std::uint32_t(n));
  CHECK(c.header.actionDim == 3);
  CHECK(c.header.unitsPerNetwork == std::vector<std::uint32_t>{std::uint32_t(original.units())});
  CHECK(c.header.trials == 5);
  CHECK(c.header.steps == 600);
  CHECK(c.header.scalarSize == sizeof(Scalar));
  CHECK(c.infoValue("wall_seconds") == "2.5");
  CHECK(c.infoValue("library_version") == AEGSBFN_VERSION_STRING);
  CHECK_FALSE(c.infoValue("compiler").empty());
}

TEST_CASE("a loaded network with a different capacity computes identical outputs",
          "[io][network]") {
  using Net = GaussianSoftmaxNetwork<Dynamic, Dynamic, double>;
  Net::Params params;
  params.initialCapacity = 5;
  params.maxUnits = 1000;
  Net original = test::makeRandomNetwork<Net>(3, 2, 60, test::testSeed(5), params);
  while (original.units() > 9) original.removeUnit(original.units() / 3);
  const Net loaded = io::decodeNetworkCheckpoint<Net>(io::encodeNetworkCheckpoint(original), "m");
  REQUIRE(loaded.capacity() != original.capacity());  // the case under test
  RandomStream rng(3);
  Eigen::VectorXd s(3);
  for (int k = 0; k < 100; ++k) {
    for (Index d = 0; d < 3; ++d) s(d) = rng.uniform(-1.0, 1.0);
    const Eigen::VectorXd a = original(s), b = loaded(s);
    REQUIRE((a.array() == b.array()).all());
  }
}

TEST_CASE("truncation at every byte offset gives a clean error and leaves the target",
          "[io][network]") {
  using Net = GaussianSoftmaxNetwork<2, 1, double>;
  const Net original = test::makeRandomNetwork<Net>(2, 1, 3, test::testSeed(21));
  const std::vector<std::uint8_t> bytes = io::encodeNetworkCheckpoint(original);
  Net target = test::makeRandomNetwork<Net>(2, 1, 5, 99);
  const auto before = core(target);
  int errors = 0;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    try {
      target = io::decodeNetworkCheckpoint<Net>(std::span(bytes).first(n), "cut");
    } catch (const CheckpointError& e) {
      ++errors;
      CHECK_FALSE(e.field().empty());
    }
  }
  CHECK(errors == int(bytes.size()));
  CHECK(core(target) == before);
}

TEST_CASE("every header bit flip and 1000 random payload bit flips are detected", "[io][network]") {
  using Net = GaussianSoftmaxNetwork<8, 3, double>;
  const std::uint64_t seed = test::testSeed(31);
  const Net original = test::makeRandomNetwork<Net>(8, 3, 10, seed);
  const std::vector<std::uint8_t> bytes = io::encodeNetworkCheckpoint(original);
  io::ByteReader r(bytes, "mem");
  r.raw("", 16);
  const std::size_t headerEnd = io::preambleSize + r.u32("");
  const std::size_t payloadLength = r.u64("");
  int undetected = 0;
  const auto tryFlip = [&](std::size_t bit) {
    std::vector<std::uint8_t> b = bytes;
    b[bit / 8] ^= std::uint8_t(1U << (bit % 8));
    try {
      (void)io::decodeNetworkCheckpoint<Net>(b, "flip");
      ++undetected;
    } catch (const CheckpointError&) {
    }
  };
  for (std::size_t bit = 0; bit < headerEnd * 8; ++bit) tryFlip(bit);
  RandomStream rng(seed);
  for (int k = 0; k < 1000; ++k) tryFlip(headerEnd * 8 + rng.below(payloadLength * 8));
  // Flips in the trailing CRC and info block are caught as well.
  for (std::size_t bit = (headerEnd + payloadLength) * 8; bit < bytes.size() * 8; bit += 3)
    tryFlip(bit);
  CHECK(undetected == 0);
}

TEST_CASE("a newer major format is rejected with the version policy message", "[io][version]") {
  using Net = GaussianSoftmaxNetwork<2, 1, double>;
  std::vector<std::uint8_t> bytes =
      io::encodeNetworkCheckpoint(test::makeRandomNetwork<Net>(2, 1, 2, 1));
  bytes[8] = 2;   // major 2
  bytes[10] = 3;  // minor 3
  try {
    (void)io::decodeNetworkCheckpoint<Net>(bytes, "new.aegc");
    FAIL("loaded a newer major version");
  } catch (const CheckpointError& e) {
    CHECK(e.problem() == "file format 2.3, this build reads <= 1.*");
    CHECK(e.field() == "format_version");
    CHECK(e.offset() == 8);
  }
  bytes[8] = 0;
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<Net>(bytes, "old.aegc"),
                    Catch::Contains("file format 0.3, this build reads <= 1.*"));
}

TEST_CASE("a newer minor of the same major loads, skipping appended header fields",
          "[io][version]") {
  using Net = GaussianSoftmaxNetwork<2, 1, double>;
  const Net original = test::makeRandomNetwork<Net>(2, 1, 4, 8);
  const auto bytes = io::encodeNetworkCheckpoint(original, {5, 600});
  const std::vector<std::uint8_t> extra{1, 2, 3, 4, 5};
  const Net loaded = io::decodeNetworkCheckpoint<Net>(reframe(bytes, 7, extra), "newer-minor");
  CHECK(core(loaded) == io::checkpointCore(bytes));
  // The same extra bytes under this build's own minor are an error, not skipped.
  CHECK_THROWS_WITH(
      io::decodeNetworkCheckpoint<Net>(reframe(bytes, 0, extra), "same-minor"),
      Catch::Contains("field 'header'") && Catch::Contains("5 unexpected trailing bytes"));
}

TEST_CASE("not a checkpoint: wrong magic, empty file, wrong algorithm", "[io][validation]") {
  using Net = GaussianSoftmaxNetwork<2, 1, double>;
  std::vector<std::uint8_t> bytes =
      io::encodeNetworkCheckpoint(test::makeRandomNetwork<Net>(2, 1, 2, 1));
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<Net>(std::span(bytes).first(0), "e"),
                    Catch::Contains("shorter than the 32-byte preamble"));
  std::vector<std::uint8_t> text(bytes.size(), 'x');
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<Net>(text, "x.aegc"),
                    Catch::Contains("x.aegc: field 'magic' at byte 0"));
  io::Checkpoint c = io::decodeCheckpoint(bytes, "mem");
  c.header.algorithm = "actor-critic/none+none/none";
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<Net>(io::encodeCheckpoint(c), "a"),
                    Catch::Contains("expected 'gsbfn-network'"));
}

TEST_CASE("load checks dimensions and scalar type against the target type", "[io][validation]") {
  using Net2 = GaussianSoftmaxNetwork<2, 1, double>;
  const auto bytes = io::encodeNetworkCheckpoint(test::makeRandomNetwork<Net2>(2, 1, 2, 1));
  using Net3 = GaussianSoftmaxNetwork<3, 1, double>;
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<Net3>(bytes, "d"),
                    Catch::Contains("network.state_dim") &&
                        Catch::Contains("this network type has state dimension 3, the file has 2"));
  using NetOut = GaussianSoftmaxNetwork<2, 2, double>;
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<NetOut>(bytes, "d"),
                    Catch::Contains("output dimension 2, the file has 1"));
  using NetF = GaussianSoftmaxNetwork<2, 1, float>;
  CHECK_THROWS_WITH(io::decodeNetworkCheckpoint<NetF>(bytes, "d"),
                    Catch::Contains("holds double parameters, this model uses float"));
  using NetDyn = GaussianSoftmaxNetwork<Dynamic, Dynamic, double>;
  const NetDyn dyn = io::decodeNetworkCheckpoint<NetDyn>(bytes, "d");
  CHECK(dyn.stateDim() == 2);
  CHECK(dyn.outDim() == 1);
}

TEST_CASE("field validation names the field and offset (CRC intact)", "[io][validation]") {
  using Net = GaussianSoftmaxNetwork<2, 1, double>;
  Net net = test::makeRandomNetwork<Net>(2, 1, 3, 4);
  REQUIRE(net.units() == 3);
  const auto bytes = io::encodeNetworkCheckpoint(net);
  const io::Checkpoint c = io::decodeCheckpoint(bytes, "mem");
  const std::vector<std::uint8_t> sec = c.sections.at(0).bytes;
  const std::int64_t base = c.sections.at(0).fileOffset;
  // Record layout, 2 -> 1 doubles: dims 8, kind 1, widths 16, max/initial 16,
  // units 4, next id 8, refused 8 (61 bytes); then per unit id 8, age 8, xi 8,
  // centre 16, weight 8, eligibility 8 (56 bytes).
  constexpr std::size_t unitsAt = 41, unit0 = 61, unitSize = 56;
  auto expectError = [&](std::vector<std::uint8_t> s, const std::string& field, std::int64_t at,
                         const std::string& text) {
    try {
      (void)io::decodeNetworkCheckpoint<Net>(withSection(bytes, s), "v.aegc");
      FAIL("accepted: " << field);
    } catch (const CheckpointError& e) {
      CHECK(e.field() == field);
      CHECK(e.offset() == base + at);
      CHECK_THAT(e.problem(), Catch::Contains(text));
    }
  };
  {
    auto s = sec;
    patch(s, 9, 0.0);  // width of dimension 0
    expectError(s, "network.shape[0]", 9, "expected a width entry > 0, got 0");
  }
  {
    auto s = sec;
    patch(s, unit0 + 40, std::numeric_limits<double>::quiet_NaN());  // unit 0 weight
    expectError(s, "network.unit[0].weights", unit0 + 40, "expected a finite value, got nan");
  }
  {
    auto s = sec;
    std::copy(sec.begin() + unit0, sec.begin() + unit0 + 8,
              s.begin() + unit0 + unitSize);  // unit 1 id := unit 0 id
    expectError(s, "network.unit.id", unitsAt + 4, "appears twice");
  }
  {
    auto s = sec;
    patch(s, unit0, std::uint64_t(1000));  // id beyond next id
    expectError(s, "network.unit[0].id", unit0, "below next_unit_id");
  }
  {
    auto s = sec;
    patch(s, unit0 + 8, std::uint64_t(-5));  // negative age
    expectError(s, "network.unit[0].age_steps", unit0 + 8, "expected >= 0, got -5");
  }
  {
    auto s = sec;
    patch(s, unitsAt, std::uint32_t(4));  // one unit more than the record holds
    expectError(s, "network.units (4 records of 56 bytes)", unitsAt + 20,
                "needs 224 bytes but only 168 remain");
  }
  {
    auto s = sec;
    patch(s, 25, std::uint64_t(2));  // max_units below the unit count
    expectError(s, "network.units", unitsAt, "expected <= max_units = 2");
  }
  {
    auto s = sec;
    s.push_back(0);
    expectError(s, "network", std::int64_t(sec.size()), "1 unexpected trailing bytes");
  }
}

TEST_CASE("saving refuses a non-finite network and names the parameter", "[io][network]") {
  using Net = GaussianSoftmaxNetwork<2, 2, double>;
  Net net = test::makeRandomNetwork<Net>(2, 2, 4, 6);
  net.weights(2)(1) = std::numeric_limits<double>::infinity();
  try {
    (void)io::encodeNetworkCheckpoint(net);
    FAIL("saved a non-finite network");
  } catch (const CheckpointError& e) {
    CHECK(e.field() == concat("network.unit[2].weights[1] = inf (unit id ", net.unitId(2), ")"));
    CHECK(e.problem() == "refusing to save a model with a non-finite parameter");
  }
  net.weights(2)(1) = 0.0;
  net.eligibility()(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(io::encodeNetworkCheckpoint(net),
                    Catch::Contains("network.unit[0].eligibility[0] = nan"));
  net.eligibility()(0, 0) = 0.0;
  net.activationTrace()(3) = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(io::encodeNetworkCheckpoint(net),
                    Catch::Contains("network.unit[3].activation_trace[0] = -inf"));
}

TEST_CASE("an empty network round-trips", "[io][network]") {
  using Net = GaussianSoftmaxNetwork<Dynamic, 1, float>;
  const Net net(Net::Shape::uniform(4, 2.0f));
  const auto bytes = io::encodeNetworkCheckpoint(net, {5, 600});
  const Net loaded = io::decodeNetworkCheckpoint<Net>(bytes, "empty");
  CHECK(loaded.units() == 0);
  CHECK(loaded.stateDim() == 4);
  CHECK(core(loaded) == io::checkpointCore(bytes));
}
