// examples/classic/pendulum_setup.hpp - the defaults and config keys of
// aegsbfn-pendulum (Gymnasium Pendulum-v1), as a learning-program Setup
// (common/learning_program.hpp). The tests build their agents from it, so
// they learn with exactly the program's defaults.
//
// Defaults (docs/classic.md explains each and how they were tuned):
// observation (cos, sin, thetadot); u_max = 2 N m (the task's torque bound);
// gamma 0.95 per 0.05 s step, alpha 0.05, beta 0.5, lambda 0.6, actor trace
// actor_lambda 0.6; white Gaussian noise, sigma 1.5; actor shape
// diag(2, 2, 0.5), critic shape diag(3, 3, 0.75); AE xi_max 9.5; 300 trials
// (60 000 steps).
//
// Thread safety: plain data.
#pragma once

#include <stdexcept>
#include <string>

#include "aegsbfn/learning/white_gaussian_noise.hpp"
#include "classic/pendulum.hpp"
#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::examples {

struct PendulumSetup {
  using TaskType = Pendulum;
  using Noise = WhiteGaussianNoise;
  static constexpr int StateDim = 3;
  static constexpr int ActionDim = 1;
  static constexpr const char* program = "aegsbfn-pendulum";
  static constexpr const char* summary =
      "AE-GSBFN actor-critic on Gymnasium Pendulum-v1 (swing up and hold; greedy mean return "
      ">= -200 is the target).";

  Pendulum::Params task;
  Noise::Params noise{.sigma = 1.5};
  AgentConfig agent = [] {
    AgentConfig c;  // lambda and the AE values other than xi_max are the library's
    c.learner.critic.gamma = 0.95;
    c.learner.actor.alpha = 0.05;
    c.learner.critic.beta = 0.5;
    c.learner.actor.lambda = 0.6;
    c.learner.dt = 0.05;
    c.learner.actor.uMax = {2.0};
    c.actorShape = {2.0, 2.0, 0.5};
    c.criticShape = {3.0, 3.0, 0.75};
    c.growth.xiMax = 9.5;  // see docs/classic.md: 5 eliminates the units that hold it up
    c.gridLower = {-1.0, -1.0, -8.0};
    c.gridUpper = {1.0, 1.0, 8.0};
    c.gridCounts = {7.0, 7.0, 9.0};
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 300;
    r.evalEpisodes = 100;
    return r;
  }();

  void declare(ParameterTable& t) {
    t.add("task.max_steps", &task.maxSteps, "steps per episode (Pendulum-v1: 200)");
    t.add("task.initial_angle", &task.initialAngle, "theta(0) ~ U[-this, this], rad (pi)");
    t.add("task.initial_speed", &task.initialSpeed, "thetadot(0) ~ U[-this, this], rad/s (1)");
    t.add("noise.sigma", &noise.sigma, "white Gaussian exploration noise, pre-squash units");
  }
  [[nodiscard]] Pendulum makeTask() const {
    if (agent.learner.dt != task.dt)
      throw std::invalid_argument("agent.dt = " + std::to_string(agent.learner.dt) +
                                  " differs from the task's step, " + std::to_string(task.dt) +
                                  " s (Pendulum-v1's dt)");
    return Pendulum(task);
  }
};

}  // namespace aegsbfn::examples
