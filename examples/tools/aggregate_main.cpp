// aegsbfn-aggregate: the numbers of a repeated experiment from its run
// folders alone (one folder per method and seed, each holding monitor.csv
// and, when the run finished, summary.json), e.g. after a Slurm array.
//
// Per task and method it reports the number of seeds, how many succeeded,
// the median/min/max first successful trial (and its median over all
// seeds), the successful trials per run, mean +- sd of the actor and critic
// units at the last trial (and at --units-at), and the success rate over
// the last 100 trials, how many runs' final greedy controller succeeded in
// every evaluation episode (summary.json eval_successes of eval_episodes)
// and the perturbed-start success rate (perturbed_eval_*, mean +- sd and
// runs at >= 90 %), how many runs the stop rule run.stop_when_kept ended
// early (summary.json stopped_at_trial) and the median/min/max trial they
// stopped at; per pair of methods of a task, the seed-by-seed comparison of
// their units (docs/plotting.md). At --units-at a run stopped before that
// trial counts with its last row (its learner is frozen); a run that has
// not reached it otherwise is left out. Writes OUT (JSON) and OUT with
// extension .txt (the same as a table), and prints the table.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common/cli_numbers.hpp"

#include "method_summary.hpp"
#include "run_folder.hpp"

int main(int argc, char** argv) try {
  using namespace aegsbfn::tools;
  CLI::App app{
      "Aggregates the run folders below RUNS_DIR (every folder holding a monitor.csv), grouped "
      "by task and method (summary.json 'growth', else the parent folder's name)."};
  std::string runsDir, out;
  std::size_t window = 100;
  app.add_option("RUNS_DIR", runsDir, "folder searched recursively for run folders")->required();
  app.add_option("--out", out,
                 "aggregate JSON to write (default RUNS_DIR/aggregate.json); the table goes to "
                 "the same name with extension .txt");
  aegsbfn::examples::addWholeNumberOption(app, "--last", window,
                                          "trials at the end of each run for the success rate", 1);
  long unitsAt = 0;
  aegsbfn::examples::addWholeNumberOption(
      app, "--units-at", unitsAt,
      "also report the actor and critic units at this trial (the paper's Fig. 9 compares them "
      "at trial 2922); a run stopped earlier by run.stop_when_kept counts with its last units",
      1L);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (out.empty()) out = (std::filesystem::path(runsDir) / "aggregate.json").string();

  const auto runs = findRunFolders(runsDir);
  for (const RunFolder& r : runs) {
    if (r.hasSummary && r.summaryFirstSuccess != r.firstSuccessTrial())
      std::cerr << "warning: " << (r.path / "summary.json").string()
                << ": first_success_trial differs from monitor.csv; using monitor.csv\n";
    if (r.trial.empty())
      std::cerr << "note: " << (r.path / "monitor.csv").string() << " has no trial yet\n";
  }
  const auto summary =
      summarizeMethods(runs, window, unitsAt > 0 ? std::optional<long>(unitsAt) : std::nullopt);
  const auto pairs = comparePairs(runs);
  if (const auto parent = std::filesystem::path(out).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);
  const std::string table = summaryTable(summary, pairs);
  {
    std::ofstream json(out, std::ios::binary);
    json << summaryJson(summary, pairs);
    if (!json) throw std::runtime_error(out + ": cannot write");
  }
  const std::string tablePath = std::filesystem::path(out).replace_extension(".txt").string();
  {
    std::ofstream txt(tablePath, std::ios::binary);
    txt << table;
    if (!txt) throw std::runtime_error(tablePath + ": cannot write");
  }
  std::cout << runs.size() << " run folders below " << runsDir << "\n\n"
            << table << "\nwrote " << out << " and " << tablePath << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "aegsbfn-aggregate: error: " << e.what() << "\n";
  return 1;
}
