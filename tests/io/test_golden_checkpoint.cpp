// The golden files in tests/data/checkpoints/ were written once by
// make_golden_checkpoints (this folder) and are committed; every later
// version of the library must keep loading them (docs/checkpoints.md).
// Beside each file, <name>.expected holds seeded states
// and the outputs the saved model gave for them.
#include <catch2/catch.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "agent_test_support.hpp"
#include "golden_models.hpp"

using namespace aegsbfn;

namespace {
const std::filesystem::path goldenDir =
    std::filesystem::path(AEGSBFN_TEST_DATA_DIR) / "checkpoints";

struct Expected {
  std::vector<std::vector<double>> states, outputs;
};

Expected readExpected(const std::filesystem::path& p) {
  std::ifstream in(p);
  REQUIRE(in);
  Expected e;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto arrow = line.find(" -> ");
    REQUIRE(arrow != std::string::npos);
    const auto numbers = [](const std::string& s) {
      std::vector<double> v;
      std::istringstream words(s);
      std::string w;
      while (words >> w) {
        double x = 0;
        const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
        REQUIRE(r.ec == std::errc());
        v.push_back(x);
      }
      return v;
    };
    e.states.push_back(numbers(line.substr(0, arrow)));
    e.outputs.push_back(numbers(line.substr(arrow + 4)));
  }
  return e;
}

/// The file was written by this compiler with these flags.
bool writtenByThisBuild(const std::vector<std::uint8_t>& bytes, const std::string& source) {
  const io::Checkpoint c = io::decodeCheckpoint(bytes, source);
  const auto here = io::systemInfo();
  const auto value = [&](const char* key) {
    for (const auto& [k, v] : here)
      if (k == key) return v;
    return std::string();
  };
  return c.infoValue("compiler") == value("compiler") &&
         c.infoValue("build_flags") == value("build_flags");
}

bool close(double got, double want, double eps) {
  return std::abs(got - want) <= 64 * eps * (1 + std::abs(want));
}

template <class Net>
void checkGolden(const std::string& name, Index stateDim) {
  const auto file = goldenDir / (name + ".aegc");
  const auto bytes = io::readFileBytes(file);
  Net net = test::golden::template makeNetwork<Net>(stateDim);  // a different network, replaced
  io::loadNetworkCheckpoint(file, net);
  // The format is a pure function of the model: re-saving reproduces the core bytes.
  CHECK(io::checkpointCore(io::encodeNetworkCheckpoint(net, {7, 1234})) ==
        io::checkpointCore(bytes));
  const Expected e = readExpected(goldenDir / (name + ".expected"));
  REQUIRE(e.states.size() == 100);
  int exact = 0;
  for (std::size_t k = 0; k < e.states.size(); ++k) {
    typename Net::StateVector s(stateDim);
    for (Index d = 0; d < stateDim; ++d)
      s(d) = typename Net::ScalarType(e.states[k][std::size_t(d)]);
    const auto y = net(s);
    REQUIRE(std::size_t(y.size()) == e.outputs[k].size());
    bool same = true;
    for (Index j = 0; j < y.size(); ++j) {
      const double want = e.outputs[k][std::size_t(j)];
      // Within a few ulps: the loaded model is bit-identical (the re-save
      // check above), but the last bits of its outputs depend on the
      // compiler and on the library's evaluation kernel, which may change
      // between versions (it did when evaluate() got its own exp kernel).
      CHECK(close(double(y(j)), want, std::numeric_limits<typename Net::ScalarType>::epsilon()));
      same = same && double(y(j)) == want;
    }
    exact += same;
  }
  // Reported, not required (see above).
  if (writtenByThisBuild(bytes, file.string()))
    WARN(name << ": " << exact << " of 100 outputs bit-identical with the build that wrote it");
}
}  // namespace

TEST_CASE("golden network checkpoint, format 1.0, double", "[io][golden]") {
  checkGolden<test::golden::NetD>("network-1.0-double", 3);
}

TEST_CASE("golden network checkpoint, format 1.0, float, dynamic dims", "[io][golden]") {
  checkGolden<test::golden::NetF>("network-1.0-float", 4);
}

TEST_CASE("golden agent checkpoint, format 1.0", "[io][golden][agent]") {
  const auto file = goldenDir / "agent-1.0-double.aegc";
  const auto bytes = io::readFileBytes(file);
  test::TestAgent agent = test::makeTestAgent(1);
  io::loadAgentCheckpoint(file, agent);
  CHECK(agent.counters().trials == 3);
  CHECK(io::checkpointCore(io::encodeAgentCheckpoint(agent)) == io::checkpointCore(bytes));
  const Expected e = readExpected(goldenDir / "agent-1.0-double.expected");
  REQUIRE(e.states.size() == 100);
  int exact = 0;
  for (std::size_t k = 0; k < e.states.size(); ++k) {
    const test::TestAgent::StateVector s(e.states[k][0], e.states[k][1]);
    const double u = agent.greedyAction(s)(0), v = agent.value(s);
    CHECK(close(u, e.outputs[k][0], std::numeric_limits<double>::epsilon()));
    CHECK(close(v, e.outputs[k][1], std::numeric_limits<double>::epsilon()));
    exact += u == e.outputs[k][0] && v == e.outputs[k][1];
  }
  if (writtenByThisBuild(bytes, file.string()))
    WARN(exact << " of 100 outputs bit-identical with the build that wrote it");
}
