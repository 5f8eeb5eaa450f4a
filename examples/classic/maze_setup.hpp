// examples/classic/maze_setup.hpp - the defaults and config keys of
// aegsbfn-maze (the dead-end maze of maze.hpp), as a learning-program Setup
// (common/learning_program.hpp). The tests build their agents from it.
//
// Defaults (docs/classic.md explains each and how they were chosen):
// observation (x, y) in m; dt = 0.1 s; u_max = 1 m/s per component; gamma
// 0.95, alpha 0.5, beta 0.3, lambda 0.6; white Gaussian noise sigma 1; shape
// matrices diag(1, 1) (units 1 m wide); allocation delta_max 0.1 (the
// paper's 0.5 lets the networks grow to a few units only); the paper's other
// AE values (a_min 0.4, T_add 1 s, eta 0.9, xi_max 5, T_erase 3 s); 200
// trials. Config files for the paper's values and for the lingering variant
// are in examples/classic/configs/. The summary adds failed_trials_run and
// failed_in_dead_end (failed trials of the run, and those that ended in the cup).
//
// Thread safety: plain data.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "classic/maze.hpp"
#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"
#include "common/run_outputs.hpp"

namespace aegsbfn::examples {

struct MazeSetup {
  using TaskType = Maze;
  using Noise = WhiteGaussianNoise;
  static constexpr int StateDim = 2;
  static constexpr int ActionDim = 2;
  static constexpr const char* program = "aegsbfn-maze";
  static constexpr const char* summary =
      "AE-GSBFN vs A-GSBFN actor-critic in a 2-D maze with a dead end (success: the goal is "
      "reached).";

  Maze::Params task;
  Noise::Params noise{.sigma = 1.0};
  AgentConfig agent = [] {
    AgentConfig c;  // lambda and the other AE values are the library's (the paper's)
    c.learner.critic.gamma = 0.95;
    c.learner.actor.alpha = 0.5;
    c.learner.critic.beta = 0.3;
    c.learner.dt = 0.1;
    c.learner.actor.uMax = {1.0};
    c.actorShape = {1.0, 1.0};
    c.criticShape = {1.0, 1.0};
    // see docs/classic.md: with 0.5 the networks hardly grow (1-10 units)
    c.growth.allocation.deltaMax = 0.1;
    c.gridLower = {0.5, 0.5};
    c.gridUpper = {9.5, 9.5};
    c.gridCounts = {10.0, 10.0};
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 200;
    r.evalEpisodes = 10;
    return r;
  }();

  void declare(ParameterTable& t) {
    t.add("task.max_steps", &task.maxSteps, "steps per trial");
    t.add("task.goal_reward", &task.goalReward, "reward of the step that enters the goal");
    t.add("task.distance_scale", &task.distanceScale,
          "per-step reward is -this * distance to goal (1/m)");
    t.retire("task.dt", "the step is agent.dt");
    t.add("noise.sigma", &noise.sigma, "white Gaussian exploration noise, pre-squash units");
  }
  /// The maze; its step is the agent's control period (agent.dt, its one owner).
  [[nodiscard]] Maze makeTask() const {
    Maze::Params p = task;
    p.dt = agent.learner.dt;
    return Maze(p);
  }

  /// The box spanned by the walls (for the default walls, the cup
  /// [4.5, 6] x [3.5, 6.5] m): a failed trial that ends inside it ended in
  /// the dead end.
  [[nodiscard]] static bool inDeadEnd(const Maze& m) {
    const auto& walls = m.params().walls;
    if (walls.empty()) return false;
    double x0 = walls[0].x0, x1 = walls[0].x0, y0 = walls[0].y0, y1 = walls[0].y0;
    for (const Maze::Wall& w : walls) {
      x0 = std::min({x0, w.x0, w.x1});
      x1 = std::max({x1, w.x0, w.x1});
      y0 = std::min({y0, w.y0, w.y1});
      y1 = std::max({y1, w.y0, w.y1});
    }
    const Maze::State p = m.observation();
    return p(0) >= x0 && p(0) <= x1 && p(1) >= y0 && p(1) <= y1;
  }

  /// Counts the failed trials of the run and those that ended in the dead end
  /// (carried across --resume by the checkpoint's counters).
  template <class Agent>
  void afterTrial(Agent& /*agent*/, Maze& task, const TrialStats& s,
                  const std::optional<std::filesystem::path>& /*out*/) {
    if (s.success.value_or(false)) return;
    ++failedTrials;
    if (inDeadEnd(task)) ++failedInDeadEnd;
  }
  void addRunCounters(std::vector<std::pair<std::string, std::uint64_t>>& c,
                      const Maze& /*task*/) const {
    c.emplace_back("failed_trials_run", std::uint64_t(failedTrials));
    c.emplace_back("failed_in_dead_end", std::uint64_t(failedInDeadEnd));
  }
  void restoreRunCounters(const std::map<std::string, std::uint64_t>& c) {
    failedTrials = static_cast<long long>(c.at("failed_trials_run"));
    failedInDeadEnd = static_cast<long long>(c.at("failed_in_dead_end"));
  }
  void addSummary(JsonObject& summary, const Maze& /*task*/) const {
    summary.add("failed_trials_run", failedTrials).add("failed_in_dead_end", failedInDeadEnd);
  }

  long long failedTrials = 0;     ///< failed trials of the run
  long long failedInDeadEnd = 0;  ///< of those, ended inside the cup
};

}  // namespace aegsbfn::examples
