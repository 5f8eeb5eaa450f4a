// aegsbfn-plot: SVG figures of the stand-up and stamping experiments
// (docs/plotting.md). From run folders: actor/critic units vs trial, mean +-
// sd over seeds per method (the paper's Fig. 9); success rate, return and
// trial length vs trial (Fig. 14); chest height over time in successful
// trials (Figs. 10-11); a run that run.stop_when_kept ended early is
// carried forward with its last value in the curves over seeds. From a
// trajectory CSV: stick-figure snapshots, side view of the sagittal
// stand-up (Fig. 7) or front view of the 3-D stamping (Fig. 13). From a
// stamping steps CSV: p(t) with its dominant period (Fig. 15), the right
// hip roll (Fig. 16) and the idle foot's clearance.
// Every input is read and every figure built before any file is written, so
// bad input writes nothing. A figure without input data is skipped with a
// note.
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/cli_numbers.hpp"

#include "figures.hpp"
#include "front_figure.hpp"
#include "run_folder.hpp"
#include "stamping_figures.hpp"
#include "steps_log.hpp"
#ifdef AEGSBFN_PLOT_HAVE_URDF
#include "aegsbfn/simbody/urdf_reader.hpp"
#endif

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

/// A figure to write, or the reason it is skipped.
struct Figure {
  std::optional<SvgPlot> plot;
  std::filesystem::path file;
  std::string why;
};

/// Creates outDir and writes the figures into it (skipped ones named with
/// their reason); returns the count written. Throws std::invalid_argument
/// before creating or writing anything when two figures would have the same
/// file.
int writeAll(const std::vector<Figure>& figures, const std::string& outDir) {
  for (std::size_t i = 0; i < figures.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (figures[i].file == figures[j].file)
        throw std::invalid_argument("two inputs would both write " + figures[i].file.string() +
                                    " (their files have the same name)");
  std::filesystem::create_directories(outDir);
  int written = 0;
  for (const auto& f : figures) {
    if (!f.plot) {
      std::cout << "skipped " << f.file.filename().string() << ": " << f.why << "\n";
      continue;
    }
    std::filesystem::create_directories(f.file.parent_path());
    f.plot->write(f.file.string());
    std::cout << "wrote " << f.file.string() << "\n";
    ++written;
  }
  return written;
}

std::string stem(const std::string& file) {
  return std::filesystem::path(file).stem().string();
}

/// The snapshot times: the --snapshots list, else 6 evenly spaced.
std::vector<double> snapshotTimes(const Trajectory& traj, const std::string& snapshots) {
  if (!snapshots.empty()) return parseList(snapshots, "--snapshots");
  std::vector<double> times;
  if (traj.rows() == 0) return times;
  const double t0 = traj.time().front(), t1 = traj.time().back();
  for (int k = 0; k < 6; ++k) times.push_back(t0 + (t1 - t0) * k / 5.0);
  return times;
}

/// The front-view kinematics of the URDF at modelFile.
FrontKinematics frontKinematics(const std::string& modelFile) {
#ifdef AEGSBFN_PLOT_HAVE_URDF
  return FrontKinematics(aegsbfn::readUrdf(modelFile));
#else
  throw std::runtime_error("--model " + modelFile +
                           ": this aegsbfn-plot was built without Simbody, whose XML parser the "
                           "URDF reader needs; the front view of a 3-D trajectory needs it");
#endif
}

/// The stick-figure SVG of one trajectory: the front view of a 3-D one, the
/// side view of a sagittal one; fk is made on first use.
Figure trajectoryFigure(const std::string& file, const std::string& snapshots,
                        const FigureOptions& fo, const std::string& modelFile,
                        std::optional<FrontKinematics>& fk, const std::string& outDir) {
  const Trajectory traj(file);
  const std::vector<double> times = snapshotTimes(traj, snapshots);
  std::vector<double> skipped;
  Figure f;
  if (isFrontViewTrajectory(traj)) {
    if (!fk) fk.emplace(frontKinematics(modelFile));
    f.plot = frontStickFigure(traj, *fk, times, skipped, f.why);
    f.file = std::filesystem::path(outDir) / ("front-" + stem(file) + ".svg");
  } else {
    f.plot = stickFigure(traj, times, fo, skipped, f.why);
    f.file = std::filesystem::path(outDir) / ("stick-" + stem(file) + ".svg");
  }
  for (const double t : skipped)
    std::cout << "note: " << file << ": no row near t = " << t << " s, snapshot left out\n";
  return f;
}

/// The three figures of one steps CSV; prints the dominant periods.
void stepsFigures(const std::string& file, const FigureOptions& fo, const std::string& outDir,
                  std::vector<Figure>& figures) {
  const StepsLog log(file);
  const LateralPeriods lp = lateralPeriods(log, fo);
  std::cout << file << ": " << periodText(lp, fo) << "\n";
  const std::filesystem::path dir = outDir;
  const std::string name = stem(file);
  figures.push_back({lateralFigure(log, lp, fo), dir / ("lateral-" + name + ".svg"), ""});
  figures.push_back({hipRollFigure(log, fo), dir / ("hip-roll-" + name + ".svg"), ""});
  figures.push_back({clearanceFigure(log, fo), dir / ("clearance-" + name + ".svg"), ""});
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"Writes SVG figures of learning runs (docs/plotting.md)."};
  std::string runsDir, outDir;
  std::vector<std::string> trajectories, steps;
  std::string snapshots, joints, segments;
  std::string modelFile = AEGSBFN_PLOT_MODEL_FILE;
  FigureOptions fo;
  app.add_option("RUNS_DIR", runsDir,
                 "folder searched recursively for run folders (holding monitor.csv); may be "
                 "omitted when --trajectory or --steps is given");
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
                 "trajectory CSV to draw as stick figures (repeatable; one SVG each): side view "
                 "of the sagittal stand-up, front view of the 3-D stamping (a hip_roll column)")
      ->allow_extra_args(false);
  app.add_option("--steps", steps,
                 "stamping steps CSV (steps-trial-NNNNN.csv; repeatable): lateral-, hip-roll- "
                 "and clearance-NAME.svg, and the dominant period of p(t)")
      ->allow_extra_args(false);
  app.add_option("--model", modelFile, "robot URDF of the front view")->capture_default_str();
  ex::addRealNumberOption(app, "--gait-cycle", fo.gaitCycle,
                          "template gait cycle, s (printed beside the period of p)",
                          ex::RealBound::Positive);
  ex::addRealNumberOption(app, "--min-period", fo.period.minPeriod,
                          "shortest period of p looked for, s", ex::RealBound::Positive);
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

  if (runsDir.empty() && trajectories.empty() && steps.empty())
    throw std::invalid_argument("give RUNS_DIR, --trajectory FILE, --steps FILE, or several");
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
  std::vector<Figure> figures;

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
      std::cout << "task " << task << ": " << sel.size() << " runs\n";
      const auto add = [&](const std::string& name, auto build) {
        Figure f;
        f.plot = build(f.why);
        f.file = dir / name;
        figures.push_back(std::move(f));
      };
      add("actor-units.svg", [&](std::string& why) { return unitsFigure(sel, "actor", fo, why); });
      add("critic-units.svg",
          [&](std::string& why) { return unitsFigure(sel, "critic", fo, why); });
      add("success-rate.svg", [&](std::string& why) { return successRateFigure(sel, fo, why); });
      add("return.svg", [&](std::string& why) { return returnFigure(sel, fo, why); });
      add("length.svg", [&](std::string& why) { return lengthFigure(sel, fo, why); });
      add("chest-height.svg", [&](std::string& why) { return chestHeightFigure(sel, fo, why); });
    }
  }
  std::optional<FrontKinematics> fk;
  for (const auto& file : trajectories)
    figures.push_back(trajectoryFigure(file, snapshots, fo, modelFile, fk, outDir));
  for (const auto& file : steps) stepsFigures(file, fo, outDir, figures);
  const int written = writeAll(figures, outDir);
  std::cout << written << " figure(s) written to " << outDir << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "aegsbfn-plot: error: " << e.what() << "\n";
  return 1;
}
