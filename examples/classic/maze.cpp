// aegsbfn-maze: AE-GSBFN (or A-GSBFN, --growth a) actor-critic in the
// dead-end maze of maze.hpp.
//
// Defaults (docs/classic.md explains each): observation (x, y) in m;
// dt = 0.1 s; u_max = 1 m/s per component; gamma 0.95; white Gaussian noise
// sigma 1; shape matrices diag(1, 1) (units 1 m wide); the paper's AE
// parameters (T_add 1 s, eta 0.9, xi_max 5, T_erase 3 s).
#include "classic/maze.hpp"

#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "common/learning_program.hpp"

namespace {

using aegsbfn::examples::AgentConfig;
using aegsbfn::examples::Maze;
using aegsbfn::examples::ParameterTable;
using aegsbfn::examples::RunConfig;

struct MazeSetup {
  using TaskType = Maze;
  using Noise = aegsbfn::WhiteGaussianNoise;
  static constexpr int StateDim = 2;
  static constexpr int ActionDim = 2;
  static constexpr const char* program = "aegsbfn-maze";
  static constexpr const char* summary =
      "AE-GSBFN vs A-GSBFN actor-critic in a 2-D maze with a dead end (success: the goal is "
      "reached).";

  Maze::Params task;
  Noise::Params noise{.sigma = 1.0};
  AgentConfig agent = [] {
    AgentConfig c;
    c.gamma = 0.95;
    c.alpha = 0.5;
    c.beta = 0.3;
    c.lambda = 0.6;
    c.dt = 0.1;
    c.uMax = {1.0};
    c.actorShape = {1.0, 1.0};
    c.criticShape = {1.0, 1.0};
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
    t.add("task.distance_scale", &task.distanceScale, "per-step reward is -this * distance to goal (1/m)");
    t.add("task.dt", &task.dt, "s per step (must equal agent.dt)");
    t.add("noise.sigma", &noise.sigma, "white Gaussian exploration noise, pre-squash units");
  }
  [[nodiscard]] Maze makeTask() const {
    if (task.dt != agent.dt)
      throw std::invalid_argument("task.dt = " + std::to_string(task.dt) +
                                  " differs from agent.dt = " + std::to_string(agent.dt));
    return Maze(task);
  }
  [[nodiscard]] Noise makeNoise(double /*dt*/) const { return Noise(noise); }
};

}  // namespace

int main(int argc, char** argv) {
  MazeSetup setup;
  return aegsbfn::examples::runLearningProgram<MazeSetup>(argc, argv, std::move(setup));
}
