// make_golden_checkpoints - writes the golden checkpoint files of the current
// format version and their expected outputs. Run once per new format
// version, commit the output, never regenerate an existing version's files:
//   make_golden_checkpoints tests/data/checkpoints
#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "agent_test_support.hpp"
#include "golden_models.hpp"

using namespace aegsbfn;

namespace {
std::string text(double v) {
  char b[64];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

template <class Net>
void write(const std::filesystem::path& dir, const std::string& name, Index stateDim) {
  const Net net = test::golden::makeNetwork<Net>(stateDim);
  io::saveNetworkCheckpoint(dir / (name + ".aegc"), net, {7, 1234});
  std::ofstream out(dir / (name + ".expected"));
  out << "# state -> output of " << name << ".aegc (to_chars shortest round-trip)\n";
  for (const auto& s : test::golden::states(stateDim)) {
    typename Net::StateVector x(stateDim);
    for (Index d = 0; d < stateDim; ++d) {
      x(d) = typename Net::ScalarType(s[std::size_t(d)]);
      out << (d ? " " : "") << text(double(x(d)));
    }
    const auto y = net(x);
    out << " ->";
    for (Index j = 0; j < y.size(); ++j) out << " " << text(double(y(j)));
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + name + ".expected");
  std::cout << "wrote " << (dir / (name + ".aegc")).string() << "\n";
}
/// An AE-GSBFN agent after 3 trials of MinimalTask (seed 2024); expected
/// outputs are the greedy action and the value at each golden state.
void writeAgent(const std::filesystem::path& dir, const std::string& name) {
  test::TestAgent agent = test::makeTestAgent(2024);
  MinimalTask task;
  TrainOptions options;
  options.trials = 3;
  options.seed = 2024;
  train(agent, task, options);
  io::saveAgentCheckpoint(dir / (name + ".aegc"), agent);
  std::ofstream out(dir / (name + ".expected"));
  out << "# state -> greedy action, value of " << name << ".aegc (to_chars shortest round-trip)\n";
  for (const auto& s : test::golden::states(2)) {
    const test::TestAgent::StateVector x(s[0], s[1]);
    out << text(x(0)) << " " << text(x(1)) << " -> " << text(agent.greedyAction(x)(0)) << " "
        << text(agent.value(x)) << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + name + ".expected");
  std::cout << "wrote " << (dir / (name + ".aegc")).string() << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc != 2) {
      std::cerr << "usage: make_golden_checkpoints OUTPUT_DIR\n";
      return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write<test::golden::NetD>(dir, "network-1.0-double", 3);
    write<test::golden::NetF>(dir, "network-1.0-float", 4);
    writeAgent(dir, "agent-1.0-double");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "make_golden_checkpoints: " << e.what() << "\n";
    return 1;
  }
}
