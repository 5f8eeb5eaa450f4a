// examples/classic/mountaincar_setup.hpp - the defaults and config keys of
// aegsbfn-mountaincar (Gymnasium MountainCarContinuous-v0), as a
// learning-program Setup (common/learning_program.hpp). The tests build
// their agents from it, so they learn with exactly the program's defaults.
//
// Defaults (docs/classic.md explains each and how they were tuned):
// observation (x, v); one control step is the time unit (dt = 1, so T_add =
// 100 and T_erase = 300 steps, as the paper's 1 s and 3 s at 0.01 s);
// u_max = 1; gamma 0.995, lambda 0.95, alpha 0.03, beta 0.1; low-pass
// Gaussian noise (sigma 1.5, tau 20 steps) so that exploration pushes one way
// long enough to rock the car; shape matrices diag(1/0.15, 1/0.01); AE
// xi_max 6; 100 trials.
//
// Thread safety: plain data.
#pragma once

#include <stdexcept>
#include <string>

#include "aegsbfn/learning/low_pass_noise.hpp"
#include "classic/mountain_car.hpp"
#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::examples {

struct MountainCarSetup {
  using TaskType = MountainCarContinuous;
  using Noise = LowPassNoise;
  static constexpr int StateDim = 2;
  static constexpr int ActionDim = 1;
  static constexpr const char* program = "aegsbfn-mountaincar";
  static constexpr const char* summary =
      "AE-GSBFN actor-critic on Gymnasium MountainCarContinuous-v0 (greedy mean return >= 90 "
      "is the target).";

  MountainCarContinuous::Params task;
  Noise::Params noise{.sigma = 1.5, .tau = 20.0};  // tau in steps: the agent's dt is 1
  AgentConfig agent = [] {
    AgentConfig c;
    c.learner.critic.gamma = 0.995;
    c.learner.actor.alpha = 0.03;
    c.learner.critic.beta = 0.1;
    c.learner.critic.lambda = 0.95;
    c.learner.dt = 1.0;
    c.learner.actor.uMax = {1.0};
    c.actorShape = {1.0 / 0.15, 1.0 / 0.01};
    c.criticShape = {1.0 / 0.15, 1.0 / 0.01};
    c.growth.tAdd = 100.0;
    c.growth.xiMax = 6.0;  // see docs/classic.md: 5 eliminates the units of the rocking motion
    c.growth.tErase = 300.0;
    c.gridLower = {-1.2, -0.07};
    c.gridUpper = {0.6, 0.07};
    c.gridCounts = {13.0, 15.0};
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 100;
    r.evalEpisodes = 100;
    return r;
  }();

  void declare(ParameterTable& t) {
    t.add("task.max_steps", &task.maxSteps, "steps per episode (MountainCarContinuous-v0: 999)");
    t.add("task.float32_state", &task.float32State,
          "round the state to float32 each step, as the source");
    t.add("noise.sigma", &noise.sigma,
          "low-pass Gaussian noise: stationary sigma, pre-squash units");
    t.add("noise.tau", &noise.tau, "low-pass Gaussian noise: time constant, in steps");
  }
  [[nodiscard]] MountainCarContinuous makeTask() const {
    if (agent.learner.dt != 1.0)  // the task has no time unit: one step is 1
      throw std::invalid_argument("agent.dt = " + std::to_string(agent.learner.dt) +
                                  " differs from the task's step, 1 (one control step is the "
                                  "time unit of MountainCarContinuous-v0)");
    return MountainCarContinuous(task);
  }
};

}  // namespace aegsbfn::examples
