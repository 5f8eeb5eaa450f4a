// examples/classic/swingup_setup.hpp - the defaults and config keys of
// aegsbfn-swingup (Doya's 2000 pendulum swing-up), as a learning-program
// Setup (common/learning_program.hpp). The tests build their agents from it.
//
// Defaults (docs/classic.md explains each and how they were tuned):
// observation (theta, thetadot); dt = 0.02 s; u_max = 5 N m; gamma = 0.98 =
// exp(-dt / 1 s) (Doya's 1 s discount time constant); alpha 0.5, beta 0.5,
// lambda 0.6; value-scaled Gaussian noise (Doya's rule) with sigma0 = 1,
// V0 = -25, V1 = 25; shape matrices diag(2, 1); AE xi_max 9.5 (the paper's
// other AE values); 200 trials.
//
// Thread safety: plain data.
#pragma once

#include <stdexcept>
#include <string>

#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "classic/swing_up.hpp"
#include "common/learning_program.hpp"
#include "common/parameter_table.hpp"

namespace aegsbfn::examples {

struct SwingUpSetup {
  using TaskType = SwingUp;
  using Noise = ValueScaledNoise;
  static constexpr int StateDim = 2;
  static constexpr int ActionDim = 1;
  static constexpr const char* program = "aegsbfn-swingup";
  static constexpr const char* summary =
      "AE-GSBFN actor-critic on Doya's pendulum swing-up (success: upright for more than 10 s "
      "of a 20 s trial).";

  SwingUp::Params task;
  Noise::Params noise{.sigma0 = 1.0, .v0 = -25.0, .v1 = 25.0};
  AgentConfig agent = [] {
    AgentConfig c;  // lambda and the AE values other than xi_max are the library's
    c.learner.critic.gamma = 0.98;
    c.learner.actor.alpha = 0.5;
    c.learner.critic.beta = 0.5;
    c.learner.dt = 0.02;
    c.learner.actor.uMax = {5.0};
    c.actorShape = {2.0, 1.0};
    c.criticShape = {2.0, 1.0};
    c.growth.xiMax = 9.5;  // see docs/classic.md: 5 eliminates the units that hold it up
    c.gridLower = {-3.14159265358979, -8.0};
    c.gridUpper = {3.14159265358979, 8.0};
    c.gridCounts = {15.0, 15.0};
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 200;
    r.evalEpisodes = 20;
    return r;
  }();

  void declare(ParameterTable& t) {
    t.retire("task.dt", "the control period is agent.dt");
    t.add("task.trial_seconds", &task.trialSeconds, "trial length, s");
    t.add("task.start_hanging_down", &task.startHangingDown,
          "start at theta = pi (+- start_noise) instead of Doya's theta ~ U[-pi, pi]");
    t.add("task.start_noise", &task.startNoise, "rad, with start_hanging_down");
    t.add("task.over_rotation_reward", &task.overRotationReward,
          "reward of an over-rotation failure");
    t.add("noise.sigma0", &noise.sigma0, "value-scaled noise: largest sigma, pre-squash units");
    t.add("noise.v0", &noise.v0, "value-scaled noise: sigma0 at or below this value");
    t.add("noise.v1", &noise.v1, "value-scaled noise: no noise at or above this value");
  }
  /// The task; its step is the agent's control period (agent.dt, its one owner).
  [[nodiscard]] SwingUp makeTask() const {
    SwingUp::Params p = task;
    p.dt = agent.learner.dt;
    return SwingUp(p);
  }
};

}  // namespace aegsbfn::examples
