// The stamping program's learning (label long: 250 trials of the 3-D
// plant, about a minute): with the survival preset
// (examples/stamping/presets/survival.yaml) seed 1's mean time to fall
// over trials 201-250 is clearly above both its first 50 trials and the
// hold baseline's 2.07 s (docs/stamping.md).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

/// The 4th column (time_s) of a trials.csv row.
double timeOf(const std::string& row) {
  std::stringstream ss(row);
  std::string c;
  for (int k = 0; k < 4; ++k) std::getline(ss, c, ',');
  return std::stod(c);
}

}  // namespace

TEST_CASE("aegsbfn-stamping: learning with the survival preset raises the time to fall",
          "[stamping]") {
  const fs::path out =
      fs::temp_directory_path() / ("aegsbfn-test-stamping-survival-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string preset =
      std::string(AEGSBFN_MODEL_DIR) + "/../examples/stamping/presets/survival.yaml";
  const std::string cmd = std::string(AEGSBFN_STAMPING_EXE) + " --seed 1 --trials 250 --eval 0 " +
                          "--config " + preset + " --out " + out.string() + " >/dev/null 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto rows = lines(out / "trials.csv");
  REQUIRE(rows.size() == 251);
  const auto mean = [&](std::size_t first, std::size_t last) {
    double s = 0.0;
    for (std::size_t k = first; k <= last; ++k) s += timeOf(rows[k]);
    return s / double(last - first + 1);
  };
  const double early = mean(1, 50), late = mean(201, 250);
  INFO("mean time to fall: trials 1-50 " << early << " s, trials 201-250 " << late << " s");
  CHECK(late > early + 0.4);
  CHECK(late > 2.07 + 0.4);  // the hold baseline falls at 2.07 s
}
