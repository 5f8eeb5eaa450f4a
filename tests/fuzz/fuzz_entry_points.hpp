// tests/fuzz/fuzz_entry_points.hpp - what every fuzz harness does with one
// input, shared by the libFuzzer harnesses (clang, tests/fuzz/fuzz_*.cpp)
// and the g++ replay test (tests/regression/test_fuzz_replay.cpp), so a
// crash input found by the fuzzer is replayed through exactly the same code.
//
// Each entry point hands arbitrary bytes to a real parser of outside input
// and accepts only its documented failure:
//  * checkpointInput: io::decodeCheckpoint, decodeNetworkCheckpoint (the
//    double and float golden network types) and decodeAgentCheckpoint (the
//    golden agent type) may throw io::CheckpointError whose source() is the
//    name given; a failed agent load must leave the target unchanged, and a
//    model that loads must save again. The bytes are also tried with both
//    CRCs recomputed, so that mutations reach the field parsers behind the
//    CRC check (docs/checkpoints.md, "Format 1.0").
//  * urdfInput: parseUrdf may throw std::runtime_error whose message starts
//    with the source name.
//  * configInput: ParameterTable::load (examples/common/, the YAML config of
//    every learning program) may throw std::runtime_error whose message
//    starts with the file name; a config that loads must reload from its
//    own toYaml() (the resolved config.yaml a run writes) to the same values.
// Anything else - another exception type, a broken promise above (thrown as
// FuzzFinding), a crash or a sanitizer report - is a finding.
//
// Thread safety: configInput uses one temporary file per process; call the
// entry points from one thread (as libFuzzer does).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <unistd.h>

#include "../io/agent_test_support.hpp"
#include "../io/golden_models.hpp"
#include "aegsbfn/core/types.hpp"
#include "aegsbfn/io/agent_checkpoint.hpp"
#include "aegsbfn/io/checkpoint_file.hpp"
#include "aegsbfn/io/crc32.hpp"
#include "aegsbfn/io/network_checkpoint.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"
#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::fuzz {

/// A broken promise of a parser (not a crash, but as much a bug).
struct FuzzFinding : std::logic_error {
  using std::logic_error::logic_error;
};

namespace detail {

inline std::uint32_t readU32(std::span<const std::uint8_t> b, std::size_t at) {
  return std::uint32_t(b[at]) | std::uint32_t(b[at + 1]) << 8 | std::uint32_t(b[at + 2]) << 16 |
         std::uint32_t(b[at + 3]) << 24;
}

inline void writeU32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + std::size_t(k)] = std::uint8_t(v >> (8 * k));
}

/// The bytes with both CRCs recomputed, or empty when the stated lengths do
/// not fit the size (then the CRCs are never reached anyway).
inline std::vector<std::uint8_t> withRepairedCrcs(std::span<const std::uint8_t> b) {
  if (b.size() < io::preambleSize + 12) return {};
  const std::uint64_t h = readU32(b, 16);
  const std::uint64_t p = std::uint64_t(readU32(b, 20)) | std::uint64_t(readU32(b, 24)) << 32;
  const std::uint64_t size = b.size();
  if (h > size || p > size || io::preambleSize + h + p + 12 > size) return {};
  const std::size_t coreEnd = std::size_t(io::preambleSize + h + p);
  const std::uint64_t t = readU32(b, coreEnd + 4);
  if (coreEnd + 12 + t != size) return {};
  std::vector<std::uint8_t> out(b.begin(), b.end());
  writeU32(out, coreEnd, io::crc32(std::span(out).first(coreEnd)));
  writeU32(out, coreEnd + 8 + std::size_t(t),
           io::crc32(std::span(out).subspan(coreEnd + 4, std::size_t(t) + 4)));
  return out;
}

inline void expectSource(const io::CheckpointError& e, const std::string& source,
                         const char* what) {
  if (e.source() != source)
    throw FuzzFinding(concat(what, ": CheckpointError names source '", e.source(), "', expected '",
                             source, "': ", e.what()));
}

template <class Net>
void tryNetwork(std::span<const std::uint8_t> bytes, const std::string& source) {
  Net net = [&] {
    try {
      return io::decodeNetworkCheckpoint<Net>(bytes, source);
    } catch (const io::CheckpointError& e) {
      expectSource(e, source, "decodeNetworkCheckpoint");
      throw;
    }
  }();
  // Loaded means validated: every parameter finite, so it saves and reloads.
  const std::vector<std::uint8_t> again = io::encodeNetworkCheckpoint(net);
  (void)io::decodeNetworkCheckpoint<Net>(again, "re-encoded");
}

inline void tryAgent(std::span<const std::uint8_t> bytes, const std::string& source) {
  using Agent = test::TestAgent;
  static const std::vector<std::uint8_t> freshCore =
      io::checkpointCore(io::encodeAgentCheckpoint(test::makeTestAgent(1)));
  Agent agent = test::makeTestAgent(1);
  try {
    io::decodeAgentCheckpoint(bytes, source, agent);
  } catch (const io::CheckpointError& e) {
    expectSource(e, source, "decodeAgentCheckpoint");
    if (io::checkpointCore(io::encodeAgentCheckpoint(agent)) != freshCore)
      throw FuzzFinding(
          concat("decodeAgentCheckpoint changed the target before failing: ", e.what()));
    return;
  }
  const std::vector<std::uint8_t> again = io::encodeAgentCheckpoint(agent);
  Agent other = test::makeTestAgent(1);
  io::decodeAgentCheckpoint(again, "re-encoded", other);
}

inline void tryAllDecoders(std::span<const std::uint8_t> bytes, const std::string& source) {
  try {
    (void)io::decodeCheckpoint(bytes, source);
  } catch (const io::CheckpointError& e) {
    expectSource(e, source, "decodeCheckpoint");
    return;  // every typed decoder starts with decodeCheckpoint
  }
  try {
    tryNetwork<test::golden::NetD>(bytes, source);
  } catch (const io::CheckpointError&) {
  }
  try {
    tryNetwork<test::golden::NetF>(bytes, source);
  } catch (const io::CheckpointError&) {
  }
  tryAgent(bytes, source);
}

/// Fills a ParameterTable with the keys of every learning program (run.*,
/// agent.*) plus one key of each remaining value type.
struct ConfigValues {
  examples::RunConfig run;
  examples::AgentConfig agent;
  int count = 3;
  bool flag = false;
  std::string word = "text";
  examples::ParameterTable table;
  ConfigValues() {
    run.declare(table);
    agent.declare(table);
    table.add("task.count", &count, "an int");
    table.add("task.flag", &flag, "a bool");
    table.add("task.word", &word, "a free word");
  }
  ConfigValues(const ConfigValues&) = delete;
  ConfigValues& operator=(const ConfigValues&) = delete;
};

/// The per-process scratch file the config harness writes each input into;
/// removed when the process exits normally.
class ConfigScratchFile {
 public:
  ConfigScratchFile()
      : path_(std::filesystem::temp_directory_path() /
              concat("aegsbfn-fuzz-config-", ::getpid(), ".yaml")) {}
  ~ConfigScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  ConfigScratchFile(const ConfigScratchFile&) = delete;
  ConfigScratchFile& operator=(const ConfigScratchFile&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

inline void writeFile(const std::filesystem::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), std::streamsize(text.size()));
  if (!out) throw std::runtime_error("fuzz: cannot write " + p.string());
}

}  // namespace detail

/// One checkpoint input (any bytes).
inline void checkpointInput(std::span<const std::uint8_t> bytes) {
  detail::tryAllDecoders(bytes, "fuzz.aegc");
  const std::vector<std::uint8_t> repaired = detail::withRepairedCrcs(bytes);
  if (!repaired.empty()) detail::tryAllDecoders(repaired, "fuzz-crc.aegc");
}

/// One URDF input (any bytes).
inline void urdfInput(std::span<const std::uint8_t> bytes) {
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  try {
    const RobotModel model = parseUrdf(text, "fuzz.urdf");
    if (model.links.empty()) throw FuzzFinding("parseUrdf returned a model without links");
  } catch (const std::runtime_error& e) {
    const std::string_view message = e.what();
    if (message.substr(0, 10) != "fuzz.urdf:")
      throw FuzzFinding(concat("parseUrdf error does not start with the source name: ", message));
    // checkXmlWellFormed accepted text that SimTK::Xml then rejected: the
    // check is looser than the parser it guards.
    if (message.starts_with("fuzz.urdf: not well-formed XML (SimTK::Xml): "))
      throw FuzzFinding(
          concat("SimTK::Xml rejected text that checkXmlWellFormed accepted: ", message));
  }
}

/// One YAML config input (any bytes).
inline void configInput(std::span<const std::uint8_t> bytes) {
  static const detail::ConfigScratchFile scratch;
  const std::filesystem::path& file = scratch.path();
  const std::string name = file.string();
  detail::writeFile(file,
                    std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  detail::ConfigValues first;
  try {
    first.table.load(name);
  } catch (const std::runtime_error& e) {
    if (std::string_view(e.what()).substr(0, name.size()) != name)
      throw FuzzFinding(
          concat("ParameterTable::load error does not start with the file name: ", e.what()));
    return;
  }
  const std::string resolved = first.table.toYaml();
  detail::writeFile(file, resolved);
  detail::ConfigValues second;
  try {
    second.table.load(name);
  } catch (const std::runtime_error& e) {
    throw FuzzFinding(concat("the resolved config does not load again: ", e.what(),
                             "\n--- resolved config:\n", resolved));
  }
  if (second.table.toYaml() != resolved)
    throw FuzzFinding(concat("the resolved config reloads to different values:\n", resolved,
                             "--- became:\n", second.table.toYaml()));
}

}  // namespace aegsbfn::fuzz
