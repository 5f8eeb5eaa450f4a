// monitor.csv with a last line cut short by a killed writer: readMonitor
// refuses it by default and leaves it out with MonitorTail::DropTorn;
// truncateMonitor (the resume path) drops it and keeps every complete row.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "aegsbfn/io/monitor_reader.hpp"
#include "aegsbfn/io/monitor_writer.hpp"
#include "io_test_support.hpp"

using namespace aegsbfn;

namespace {

io::MonitorRow tornTestRow(std::uint64_t trial) {
  io::MonitorRow r;
  r.r = -100.25 * double(trial);
  r.l = 50;
  r.t = 0.5 * double(trial);
  r.trial = trial;
  r.success = trial == 3;
  r.actorUnits = std::int64_t(trial);
  r.criticUnits = 2;
  r.allocations = trial;
  r.eliminations = 0;
  return r;
}

}  // namespace

TEST_CASE("monitor.csv: a torn last row is an error when read strictly, dropped on resume",
          "[io][monitor]") {
  test::ScratchDir dir("monitor-torn");
  const auto path = dir / "monitor.csv";
  {
    io::MonitorWriter w(path, "T", 10.0);
    for (std::uint64_t k = 1; k <= 4; ++k) w.write(tornTestRow(k));
  }
  const std::string whole = formatMonitorRow(tornTestRow(5));
  for (std::size_t cut = 1; cut < whole.size(); ++cut) {  // every length short of the newline
    INFO("row 5 cut after " << cut << " of " << whole.size() << " characters");
    test::ScratchDir copy("monitor-torn-copy");
    const auto file = copy / "monitor.csv";
    std::filesystem::copy_file(path, file);
    std::ofstream(file, std::ios::app) << whole.substr(0, cut);
    CHECK_THROWS_WITH(io::readMonitor(file), Catch::Contains(":7: incomplete last line"));
    const io::MonitorLog lenient = io::readMonitor(file, io::MonitorTail::DropTorn);
    CHECK(lenient.tornLastLine);
    CHECK(lenient.rows.size() == 4);
    const io::MonitorLog kept = io::truncateMonitor(file, 3);
    REQUIRE(kept.rows.size() == 3);
    for (std::uint64_t k = 1; k <= 3; ++k) CHECK(kept.rows[k - 1] == tornTestRow(k));
    const io::MonitorLog back = io::readMonitor(file);  // strict again: the file is whole
    CHECK_FALSE(back.tornLastLine);
    CHECK(back.rows == kept.rows);
  }
  // A cut first line or header is not a row: refused in both modes.
  std::ofstream(dir / "head.csv") << "#{\"t_start\": 1, \"env_id\": \"T\"}\nr,l,t,tri";
  CHECK_THROWS_WITH(io::readMonitor(dir / "head.csv", io::MonitorTail::DropTorn),
                    Catch::Contains(":2: incomplete last line"));
  CHECK_THROWS_WITH(io::truncateMonitor(dir / "head.csv", 0),
                    Catch::Contains(":2: incomplete last line"));
}
