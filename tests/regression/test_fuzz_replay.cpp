// Replays every seed (tests/fuzz/corpus/<harness>/) and every crash input the
// fuzzers found (tests/fuzz/regression/<harness>/) through the libFuzzer
// harnesses' own entry points, under the normal compiler (g++ in CI, also in
// the ASan+UBSan build). docs/testing.md, "Fuzzers".
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "fuzz_entry_points.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path fuzzDir = AEGSBFN_FUZZ_DIR;

std::vector<fs::path> inputsOf(const std::string& harness,
                               std::initializer_list<const char*> kinds = {"corpus",
                                                                           "regression"}) {
  std::vector<fs::path> files;
  for (const char* kind : kinds) {
    const fs::path dir = fuzzDir / kind / harness;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> bytesOf(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class EntryPoint>
void replay(const std::string& harness, EntryPoint entryPoint, std::size_t minimumSeeds) {
  const std::vector<fs::path> files = inputsOf(harness, {"corpus", "regression"});
  REQUIRE(files.size() >= minimumSeeds);
  for (const fs::path& f : files) {
    INFO("input " << f.string());
    const std::vector<std::uint8_t> bytes = bytesOf(f);
    CHECK_NOTHROW(entryPoint(std::span<const std::uint8_t>(bytes)));
  }
}

}  // namespace

TEST_CASE("fuzz inputs: checkpoint loader", "[regression][fuzz][checkpoint]") {
  replay("checkpoint", aegsbfn::fuzz::checkpointInput, 3);
}

TEST_CASE("fuzz inputs: URDF reader", "[regression][fuzz][urdf]") {
  replay("urdf", aegsbfn::fuzz::urdfInput, 2);
}

TEST_CASE("fuzz inputs: YAML experiment config", "[regression][fuzz][config]") {
  replay("config", aegsbfn::fuzz::configInput, 2);
}

// Findings reported to their owner and not fixed yet (tests/fuzz/open/README.md):
// each runs in a child process (an abort or a sanitizer report then ends only
// the child) so the log shows them, without failing the suite. With the fix,
// move the input to tests/fuzz/regression/<harness>/.
template <class EntryPoint>
void replayOpen(const std::string& harness, EntryPoint entryPoint) {
  for (const fs::path& f : inputsOf(harness, {"open"})) {
    const std::vector<std::uint8_t> bytes = bytesOf(f);
    std::fflush(nullptr);
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      int code = 0;
      try {
        entryPoint(std::span<const std::uint8_t>(bytes));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", f.c_str(), e.what());
        code = 1;
      }
      std::fflush(nullptr);
      ::_exit(code);
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    INFO("open finding " << f.string()
                         << (WIFSIGNALED(status) ? " killed the child by signal "
                                                 : " exited with status ")
                         << (WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status)));
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  }
}

TEST_CASE("fuzz inputs: open findings (expected to fail until fixed)",
          "[regression][fuzz][open][!mayfail]") {
  replayOpen("checkpoint", aegsbfn::fuzz::checkpointInput);
  replayOpen("urdf", aegsbfn::fuzz::urdfInput);
  replayOpen("config", aegsbfn::fuzz::configInput);
}

// The entry points must be able to fail: a seed that loads must be accepted,
// and a broken promise must surface as FuzzFinding, not be swallowed.
TEST_CASE("fuzz entry points accept a valid file and reject a damaged one", "[regression][fuzz]") {
  const auto golden = bytesOf(fuzzDir / "corpus" / "checkpoint" / "agent-1.0-double.aegc");
  aegsbfn::test::TestAgent agent = aegsbfn::test::makeTestAgent(1);
  aegsbfn::io::decodeAgentCheckpoint(golden, "golden", agent);
  CHECK(agent.counters().trials == 3);

  std::vector<std::uint8_t> damaged = golden;
  damaged[40] ^= 0x20;  // inside the header: the CRC check refuses it
  CHECK_THROWS_AS(aegsbfn::io::decodeCheckpoint(damaged, "damaged"), aegsbfn::io::CheckpointError);
  const auto repaired = aegsbfn::fuzz::detail::withRepairedCrcs(damaged);
  REQUIRE(repaired.size() == damaged.size());
  // With the CRCs recomputed the CRC check passes, so whatever is refused now
  // is refused by a field check behind it (the point of repairing them).
  try {
    (void)aegsbfn::io::decodeCheckpoint(repaired, "repaired");
  } catch (const aegsbfn::io::CheckpointError& e) {
    INFO(e.what());
    CHECK(std::string(e.what()).find("CRC-32 mismatch") == std::string::npos);
  }
  CHECK_NOTHROW(aegsbfn::fuzz::checkpointInput(damaged));

  const std::string notUrdf = "<robot name='r'><link name='a'/></robot>";
  CHECK_THROWS_WITH(aegsbfn::parseUrdf(notUrdf, "fuzz.urdf"), Catch::StartsWith("fuzz.urdf:"));
}
