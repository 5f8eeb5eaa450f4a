// aegsbfn-stamping-gait: writes the stamping task's gait template
// (makeStampingGait, stamping_gait.hpp) as CSV. The committed
// models/hoap1/stamping_gait.csv is this program's output with the
// defaults:
//   aegsbfn-stamping-gait --out models/hoap1/stamping_gait.csv
// Provenance of every number: models/hoap1/README.md, "Stamping gait template".
#include <fstream>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/cli_numbers.hpp"

#include "stamping/stamping_gait.hpp"

int main(int argc, char** argv) {
  aegsbfn::examples::StampingGaitParams p;
  std::string out;
  CLI::App app("Writes the HOAP-1 stamping gait template (17.9 s, 10 ms rows) as CSV.",
               "aegsbfn-stamping-gait");
  app.add_option("--out", out, "CSV file to write (default: standard output)");
  namespace ex = aegsbfn::examples;
  ex::addRealNumberOption(app, "--peak-lift", p.peakLift, "idle-foot peak of the steady steps, m",
                          ex::RealBound::Positive);
  ex::addRealNumberOption(app, "--first-peak-lift", p.firstPeakLift,
                          "idle-foot peak of the first step, m", ex::RealBound::Positive);
  ex::addRealNumberOption(app, "--duration", p.duration, "template length, s",
                          ex::RealBound::Positive);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const auto rows = aegsbfn::examples::makeStampingGait(p);
    if (out.empty()) {
      aegsbfn::examples::writeStampingGait(std::cout, rows);
      return 0;
    }
    std::ofstream f(out, std::ios::trunc);
    aegsbfn::examples::writeStampingGait(f, rows);
    if (!f) throw std::runtime_error("cannot write " + out);
    std::cerr << "aegsbfn-stamping-gait: " << rows.size() << " rows written to " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "aegsbfn-stamping-gait: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
