// tools_test_support.hpp - helpers shared by the tools tests: the fixture
// path, scratch folders, file writing and running a program.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace aegsbfn::test {

inline std::filesystem::path fixtureRuns() {
  return std::filesystem::path(AEGSBFN_TEST_DATA_DIR) / "runs";
}

/// A fresh, empty folder under the system temp folder, removed on destruction.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("aegsbfn-tools-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

inline void writeFile(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// Writes a run folder for the stop-rule tests: monitor.csv with trials 1 ..
/// actor.size() (success 1 on the last trial only, the given actor and
/// critic unit counts, of equal length) and summary.json with growth, seed
/// and, unless stoppedAt is empty, "stopped_at_trial": stoppedAt (JSON text,
/// e.g. "3" or "null").
inline void writeStopRuleRun(const std::filesystem::path& folder, const std::string& growth,
                             int seed, const std::vector<int>& actor,
                             const std::vector<int>& critic, const std::string& stoppedAt) {
  std::string monitor =
      "#{\"t_start\": 0, \"env_id\": \"standup\"}\n"
      "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n";
  for (std::size_t i = 0; i < actor.size(); ++i)
    monitor += "-1,10,0.1," + std::to_string(i + 1) + "," + (i + 1 == actor.size() ? "1" : "0") +
               "," + std::to_string(actor[i]) + "," + std::to_string(critic.at(i)) + ",0,0\n";
  writeFile(folder / "monitor.csv", monitor);
  std::string summary =
      "{\"task\": \"standup\", \"growth\": \"" + growth + "\", \"seed\": " + std::to_string(seed);
  if (!stoppedAt.empty()) summary += ", \"stopped_at_trial\": " + stoppedAt;
  writeFile(folder / "summary.json", summary + "}\n");
}

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// p in single quotes, for a shell command line (the fixtures' paths hold no
/// quote). Appended piece by piece: g++ 12 at -O3 warns (-Wrestrict, a false
/// positive) on "'" + s + "'".
inline std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

struct RunResult {
  int exitCode = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs a command line through the shell, capturing its output.
inline RunResult runCommand(const std::string& command, const std::filesystem::path& scratch) {
  const auto log = scratch / "command-output.txt";
  const std::string full = command + " > '" + log.string() + "' 2>&1";
  const int status = std::system(full.c_str());
  RunResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = readFile(log);
  return r;
}

}  // namespace aegsbfn::test
