#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/io/monitor_writer.hpp"
#include "io_test_support.hpp"

using namespace aegsbfn;

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

io::MonitorRow row(std::uint64_t trial) {
  io::MonitorRow r;
  r.r = -1234.5 + double(trial) / 3.0;
  r.l = 200;
  r.t = 0.1 * double(trial);
  r.trial = trial;
  r.success = trial % 2 == 0;
  r.actorUnits = 10 + std::int64_t(trial);
  r.criticUnits = 12;
  r.allocations = trial;
  r.eliminations = trial / 3;
  return r;
}
}  // namespace

TEST_CASE("monitor.csv is in the Stable-Baselines3 Monitor format", "[io][monitor]") {
  test::ScratchDir dir("monitor");
  const auto path = dir / "monitor.csv";
  {
    io::MonitorWriter w(path, "Pendulum-v1", 1714560000.25);
    io::MonitorRow r;
    r.r = -1234.5;
    r.l = 200;
    r.t = 0.8125;
    r.trial = 1;
    r.success = false;
    r.actorUnits = 12;
    r.criticUnits = 15;
    r.allocations = 27;
    r.eliminations = 0;
    w.write(r);
    // Flushed per row: the file is complete before the writer closes.
    CHECK(slurp(path) ==
          "#{\"t_start\": 1714560000.25, \"env_id\": \"Pendulum-v1\"}\n"
          "r,l,t,trial,success,actor_units,critic_units,allocations,eliminations\n"
          "-1234.5,200,0.8125,1,0,12,15,27,0\n");
    r.r = 0.1;  // shortest round-trip text, not 0.10000000000000001
    r.trial = 2;
    r.success = true;
    w.write(r);
  }
  const std::string text = slurp(path);
  CHECK(text.substr(text.rfind("0.1,")) == "0.1,200,0.8125,2,1,12,15,27,0\n");
}

TEST_CASE("monitor rows parse back exactly", "[io][monitor]") {
  test::ScratchDir dir("monitor-parse");
  const auto path = dir / "monitor.csv";
  {
    io::MonitorWriter w(path, "weird \"env\"\\name", 1.5e9 + 0.123456789);
    for (std::uint64_t k = 1; k <= 20; ++k) w.write(row(k));
  }
  const io::MonitorLog log = io::readMonitor(path);
  CHECK(log.envId == "weird \"env\"\\name");
  CHECK(log.tStart == 1.5e9 + 0.123456789);
  REQUIRE(log.rows.size() == 20);
  for (std::uint64_t k = 1; k <= 20; ++k) CHECK(log.rows[k - 1] == row(k));
  CHECK(io::formatMonitor(log) == slurp(path));
}

TEST_CASE("monitor reader rejects malformed files naming line and column", "[io][monitor]") {
  const std::string first = "#{\"t_start\": 10.5, \"env_id\": \"X\"}\n";
  const std::string header = std::string(io::monitorHeader) + "\n";
  CHECK_THROWS_WITH(io::parseMonitor("", "m.csv"), Catch::Contains("m.csv:1: empty file"));
  CHECK_THROWS_WITH(io::parseMonitor("r,l,t\n", "m.csv"), Catch::Contains("m.csv:1: expected '#'"));
  CHECK_THROWS_WITH(io::parseMonitor("#{\"env_id\": \"X\"}\n" + header, "m.csv"),
                    Catch::Contains("no t_start"));
  CHECK_THROWS_WITH(io::parseMonitor(first + "r,l,t\n", "m.csv"),
                    Catch::Contains("m.csv:2: expected header"));
  CHECK_THROWS_WITH(io::parseMonitor(first + header + "1,2,3,4,0,5,6,7\n", "m.csv"),
                    Catch::Contains("m.csv:3: expected 9 fields, got 8"));
  CHECK_THROWS_WITH(
      io::parseMonitor(first + header + "1,2,3,4,0,5,6,7,8\n1,2,x,4,0,5,6,7,8\n", "m.csv"),
      Catch::Contains("m.csv:4: column 3 (t): expected a number, got 'x'"));
  CHECK_THROWS_WITH(io::parseMonitor(first + header + "1,2,3,4,2,5,6,7,8\n", "m.csv"),
                    Catch::Contains("column 5 (success): expected 0 or 1, got 2"));
  CHECK_THROWS_WITH(io::parseMonitor(first + header + "1,2,3,4,0,5,6,7,8", "m.csv"),
                    Catch::Contains("m.csv:3: incomplete last line"));
  // Key order and extra keys in the JSON object are accepted (it is JSON).
  const auto log =
      io::parseMonitor("#{\"env_id\": \"Y\", \"extra\": 1, \"t_start\": 2}\n" + header, "ok");
  CHECK(log.envId == "Y");
  CHECK(log.tStart == 2.0);
}

TEST_CASE("truncateMonitor keeps the rows up to a checkpoint's trial", "[io][monitor]") {
  test::ScratchDir dir("monitor-trunc");
  const auto path = dir / "monitor.csv";
  {
    io::MonitorWriter w(path, "T", 100.0);
    for (std::uint64_t k = 1; k <= 8; ++k) w.write(row(k));
  }
  const io::MonitorLog kept = io::truncateMonitor(path, 5);
  CHECK(kept.rows.size() == 5);
  {
    auto w = io::MonitorWriter::append(path, kept.tStart);
    for (std::uint64_t k = 6; k <= 8; ++k) w.write(row(k));
  }
  const io::MonitorLog log = io::readMonitor(path);
  REQUIRE(log.rows.size() == 8);
  for (std::uint64_t k = 1; k <= 8; ++k) CHECK(log.rows[k - 1] == row(k));
  CHECK(dir.files() == std::vector<std::string>{"monitor.csv"});
}
