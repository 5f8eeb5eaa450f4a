// aegsbfn-plot: SVG figures of the stand-up experiment from run folders
// (docs/plotting.md): actor/critic units vs trial, mean +- sd over seeds per
// method (the paper's Fig. 9); success rate and return vs trial; chest
// height over time in successful trials (Figs. 10-11); stick-figure
// snapshots of recorded trials (Fig. 7). A figure without input data is
// skipped with a note.
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/cli_numbers.hpp"

#include "figures.hpp"
#include "run_folder.hpp"

namespace {

using namespace aegsbfn::tools;

std::vector<double> parseList(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size())
      throw std::invalid_argument(flag + ": expected comma-separated numbers, got '" + item + "'");
    v.push_back(x);
  }
  return v;
}

void emit(const std::optional<SvgPlot>& plot, const std::filesystem::path& file,
          const std::string& why, int& written) {
  if (!plot) {
    std::cout << "skipped " << file.filename().string() << ": " << why << "\n";
    return;
  }
  plot->write(file.string());
  std::cout << "wrote " << file.string() << "\n";
  ++written;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"Writes SVG figures of learning runs (docs/plotting.md)."};
  std::string runsDir, outDir;
  std::vector<std::string> trajectories;
  std::string snapshots, joints, segments;
  FigureOptions fo;
  app.add_option("RUNS_DIR", runsDir,
                 "folder searched recursively for run folders (holding monitor.csv); may be "
                 "omitted when only --trajectory is given");
  app.add_option("--out", outDir, "folder for the SVG files (created)")->required();
  namespace ex = aegsbfn::examples;
  ex::addWholeNumberOption(app, "--window", fo.window,
                           "moving window of success rate and return, trials", 1);
  ex::addWholeNumberOption(app, "--max-points", fo.maxPoints,
                           "points per curve at most, thinned beyond", 2);
  ex::addRealNumberOption(app, "--l-stand", fo.lStand, "chest height standing, m (reference line)");
  ex::addRealNumberOption(app, "--l-down", fo.lDown, "chest height fallen, m (reference line)");
  app.add_flag("--all-trajectories", fo.allTrajectories,
               "chest-height figure: draw every trajectory CSV, not only successful trials");
  app.add_option("--trajectory", trajectories,
                 "trajectory CSV to draw as stick figures (repeatable; one SVG each)")
      ->allow_extra_args(false);
  app.add_option("--snapshots", snapshots,
                 "comma-separated times (s) of the stick figures (default: 6 evenly spaced)");
  app.add_option("--joints", joints,
                 "hip pitch, knee and ankle pitch column names (default "
                 "hip_pitch,knee,ankle_pitch; '*_NAME' columns match too)");
  app.add_option("--segments", segments,
                 "trunk,thigh,shank,ankle-height lengths, m (default 0.2435,0.097,0.100,0.040)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (runsDir.empty() && trajectories.empty())
    throw std::invalid_argument("give RUNS_DIR, --trajectory FILE, or both");
  if (!joints.empty()) {
    std::stringstream in(joints);
    std::vector<std::string> names;
    for (std::string n; std::getline(in, n, ',');) names.push_back(n);
    if (names.size() != 3)
      throw std::invalid_argument("--joints: expected 3 names, got '" + joints + "'");
    for (std::size_t k = 0; k < 3; ++k) fo.geometry.joints[k] = names[k];
  }
  if (!segments.empty()) {
    const auto s = parseList(segments, "--segments");
    if (s.size() != 4)
      throw std::invalid_argument("--segments: expected 4 lengths, got '" + segments + "'");
    fo.geometry.trunk = s[0];
    fo.geometry.thigh = s[1];
    fo.geometry.shank = s[2];
    fo.geometry.ankleHeight = s[3];
  }
  fo.geometry.validate();
  std::filesystem::create_directories(outDir);
  int written = 0;

  if (!runsDir.empty()) {
    const auto runs = findRunFolders(runsDir);
    std::vector<std::string> tasks;
    for (const auto& r : runs)
      if (tasks.empty() || tasks.back() != r.task) tasks.push_back(r.task);
    for (const auto& task : tasks) {
      std::vector<const RunFolder*> sel;
      for (const auto& r : runs)
        if (r.task == task) sel.push_back(&r);
      std::filesystem::path dir = outDir;
      if (tasks.size() > 1) dir /= task;
      std::filesystem::create_directories(dir);
      std::cout << "task " << task << ": " << sel.size() << " runs\n";
      std::string why;
      emit(unitsFigure(sel, "actor", fo, why), dir / "actor-units.svg", why, written);
      emit(unitsFigure(sel, "critic", fo, why), dir / "critic-units.svg", why, written);
      emit(successRateFigure(sel, fo, why), dir / "success-rate.svg", why, written);
      emit(returnFigure(sel, fo, why), dir / "return.svg", why, written);
      emit(lengthFigure(sel, fo, why), dir / "length.svg", why, written);
      emit(chestHeightFigure(sel, fo, why), dir / "chest-height.svg", why, written);
    }
  }
  for (const auto& file : trajectories) {
    const Trajectory traj(file);
    std::vector<double> times;
    if (!snapshots.empty()) {
      times = parseList(snapshots, "--snapshots");
    } else if (traj.rows() > 0) {
      const double t0 = traj.time().front(), t1 = traj.time().back();
      for (int k = 0; k < 6; ++k) times.push_back(t0 + (t1 - t0) * k / 5.0);
    }
    std::vector<double> skipped;
    std::string why;
    const auto plot = stickFigure(traj, times, fo, skipped, why);
    for (const double t : skipped)
      std::cout << "note: " << file << ": no row near t = " << t << " s, snapshot left out\n";
    emit(plot,
         std::filesystem::path(outDir) /
             ("stick-" + std::filesystem::path(file).stem().string() + ".svg"),
         why, written);
  }
  std::cout << written << " figure(s) written to " << outDir << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "aegsbfn-plot: error: " << e.what() << "\n";
  return 1;
}
