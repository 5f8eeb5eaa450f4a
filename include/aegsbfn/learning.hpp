// aegsbfn/learning.hpp - the learning layer: actor, critic, noise policies,
// the actor-critic agent, the Task concept and the trial loop.
#pragma once

#include "aegsbfn/learning/actor_critic.hpp"
#include "aegsbfn/learning/actor_critic_params.hpp"
#include "aegsbfn/learning/evaluate.hpp"
#include "aegsbfn/learning/gullapalli_actor.hpp"
#include "aegsbfn/learning/low_pass_noise.hpp"
#include "aegsbfn/learning/no_noise.hpp"
#include "aegsbfn/learning/noise_policy.hpp"
#include "aegsbfn/learning/step_result.hpp"
#include "aegsbfn/learning/success_settling.hpp"
#include "aegsbfn/learning/task.hpp"
#include "aegsbfn/learning/td_lambda_critic.hpp"
#include "aegsbfn/learning/train.hpp"
#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "aegsbfn/learning/value_scaled_noise.hpp"
#include "aegsbfn/learning/white_gaussian_noise.hpp"
