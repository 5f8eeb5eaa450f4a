// examples/standup/standup_setup.hpp - the defaults and config keys of
// aegsbfn-standup (the paper's first experiment, Kanoh & Itoh 2007, §4.1),
// as a learning-program Setup (common/learning_program.hpp). aegsbfn-standup
// adds its program hooks to it (standup.cpp); aegsbfn-run reads a stand-up
// run folder's config.yaml with it (hardware/run_program.hpp), so both build
// the same task and agent from the same keys.
//
// Defaults: the paper's learner parameters (docs/standup.md): gamma 0.9,
// alpha 0.1, beta 0.02, lambda 0.6, dt 0.01 s, u_max = pi/36, M = diag(1,
// 0.57, 1, 0.57, 1, 0.57, 1, 0.57) for actor and critic, delta_max 0.5,
// a_min 0.4, T_add 1 s, eta 0.9, xi_max 5, T_erase 3 s. What the chapter
// does not give is ours, chosen so that this model can stand up (each
// choice measured, docs/reproducing.md "Presets and variants"): a
// leaned seated start pressed onto the seat (the knee target
// 0.05 rad more flexed than the posture), servo kp 100 N m/rad, targets
// kept from passing the upright stance (hip <= 0, ankle <= -0.04 rad), and
// low-pass Gaussian noise (Morimoto & Doya; sigma 0.3 pre-squash, tau
// 0.1 s) scaled down where the critic's value is high
// (value_scaled_low_pass_noise.hpp) and locked while the greedy controller
// stands (success_settling.hpp: a greedy episode after every 25th trial,
// no noise while the last one stood), the actor's weights bounded by 3
// (agent.actor_weight_bound), and learning ended once 5 greedy episodes in
// a row stood (run.stop_when_kept).
// presets/no-settling.yaml is the same without the settling, the bound and
// the stop: the paper's learner exactly, as it keeps (or loses) its success
// by itself; presets/lock-full-length.yaml keeps the lock without the bound
// and the stop; presets/settle-soft.yaml settles the noise to a tenth.
// presets/paper-model.yaml runs the plain model (the plant's servo gains,
// feet drawn back, sigma 1.0 unscaled noise).
// Task parameters and their readings: docs/standup.md.
//
// Thread safety: plain data.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aegsbfn/learning/value_scaled_low_pass_noise.hpp"
#include "aegsbfn/simbody/urdf_reader.hpp"
#include "common/learning_program.hpp"
#include "common/model_files.hpp"
#include "common/parameter_table.hpp"
#include "common/settling_run.hpp"
#include "standup/standup_task.hpp"

namespace aegsbfn::examples {

struct StandUpSetup {
  using TaskType = StandUpTask;
  using Noise = ValueScaledLowPassNoise;
  static constexpr int StateDim = 8;
  static constexpr int ActionDim = 3;
  static constexpr const char* program = "aegsbfn-standup";
  static constexpr const char* summary =
      "HOAP-1 (sagittal Simbody model) learns to stand up from a chair: actor-critic with "
      "AE-GSBFN networks, the paper's first experiment (success: standing on the feet alone, "
      "chest within 2 cm of l_stand, for the last 2 s of the 10 s trial).";

  // The experiment's model and start (ours: the chapter does not give them;
  // standUpExperimentParams()); presets/paper-model.yaml restores the plain model.
  StandUpTask::Params task = standUpExperimentParams();
  Noise::Params noise{
      .lowPass = {.sigma = 0.3, .tau = 0.1}, .v0 = -6.0, .v1 = -1.0, .minScale = 0.1};
  /// Exploration locked while the greedy controller succeeds
  /// (common/settling_run.hpp; ours, not the paper's): after every 25th
  /// trial a greedy episode; no noise while the last one stood, full noise
  /// while it fell (window 1, floor 0). Eq. 4 learns from the noise, so a
  /// controller that stands is no longer rewritten by its own exploration.
  /// floor 1 is off: the paper's method.
  /// Learning ends once 5 greedy episodes in a row stood (run.stop_when_kept;
  /// ours): the 100 trials after the first of them run without noise, so the
  /// controller is kept, and later trials could only lose it.
  SettlingConfig settling{
      .settle = {.window = 1, .floor = 0.0}, .greedyEvery = 25, .stopWhenKept = 5};
  /// Perturbed evaluation starts (--eval-perturbed; task.perturb_* keys).
  StandUpPerturbationParams perturbation;
  std::int64_t trajectoryEvery = 500;
  /// run.eval_perturbed: greedy episodes from perturbed starts after
  /// learning and with --replay (aegsbfn-standup; a key of every stand-up
  /// config, so that aegsbfn-run reads the run's config.yaml as it is).
  std::int64_t perturbedEpisodes = 20;
  AgentConfig agent = [] {
    AgentConfig c;  // the paper's learner and growth: the library's defaults (u_max pi/36)
    c.actorShape = {1.0, 0.57, 1.0, 0.57, 1.0, 0.57, 1.0, 0.57};
    c.criticShape = c.actorShape;
    c.gridLower = {-2.0, -3.0, 0.0, -3.0, -1.0, -3.0, -0.8, -3.0};
    c.gridUpper = {0.0, 3.0, 2.0, 3.0, 0.2, 3.0, 1.4, 3.0};
    c.gridCounts = {3, 3, 3, 3, 3, 3, 3, 3};
    // Actor weights clipped to [-3, 3] after each update (ours): the
    // pre-squash output stays within 3, where g' is still 0.09 (0.5 at 0), so the noise
    // keeps moving the action and eq. 4 can undo a weight that fall TD
    // errors drove up.
    c.learner.actor.weightBound = 3.0;
    return c;
  }();
  RunConfig run = [] {
    RunConfig r;
    r.trials = 3000;
    r.evalEpisodes = 1;
    return r;
  }();

  /// The task.* and noise.* keys and run.eval_perturbed (the other run.* keys
  /// and the agent.* keys are RunConfig's and AgentConfig's).
  void declare(ParameterTable& t) {
    t.add("task.model_file", &task.robotUrdf,
          "robot URDF, a relative path from the working directory (default: the project's "
          "models/hoap1/hoap1.urdf)");
    t.add("task.chair_file", &task.chairUrdf,
          "chair URDF, its first collision box the seat (default: the project's "
          "models/hoap1/chair.urdf)");
    t.add("task.trial_seconds", &task.trialSeconds, "trial length t_total, s");
    t.retire("task.dt", "the control period is agent.dt");
    t.retire("task.u_max", "the largest target change per step is agent.u_max");
    t.add("task.start_angles", &task.startAngles,
          "seated start: hip pitch, knee, ankle pitch, rad (feet drawn back by default)");
    t.add("task.start_hip_x", &task.startHipX, "start x of the hip centre in the chair frame, m");
    t.add("task.start_trunk_pitch", &task.startTrunkPitch, "start trunk pitch, rad (forward > 0)");
    t.add("task.start_target_offset", &task.startTargetOffset,
          "start servo targets minus start_angles (hip, knee, ankle), rad; held while settling");
    t.add("task.seat_height", &task.seatHeight, "seat-top height, m (0: chair.urdf's 0.108 m)");
    t.add("task.start_draw_joint_angle", &task.startDrawJointAngle,
          "drawn learning starts: +- rad on each start angle (0 on all three start_draw_* "
          "keys: every trial starts from the one settled posture; evaluations always do)");
    t.add("task.start_draw_seat_height", &task.startDrawSeatHeight,
          "drawn learning starts: +- m on the seat height");
    t.add("task.start_draw_trunk_pitch", &task.startDrawTrunkPitch,
          "drawn learning starts: +- rad on the start trunk pitch");
    t.add("task.l_stand", &task.lStand, "chest (chest_imu) height standing, m");
    t.add("task.l_down", &task.lDown, "chest height fallen, m; below it the trial fails");
    t.add("task.height_weight", &task.heightWeight,
          "weight of the reward term -(l_stand - y) / (l_stand - l_down)");
    t.add("task.fall_reward", &task.fallReward, "reward of the fall step");
    t.add("task.step_bonus", &task.stepBonus,
          "constant added to the reward of every step that does not fall (0: the reading as is)");
    t.add("task.max_forward_pitch", &task.maxForwardPitch, "trunk pitch above it is a fall, rad");
    t.add("task.max_backward_pitch", &task.maxBackwardPitch,
          "trunk pitch below minus it is a fall, rad");
    t.add("task.success_tolerance", &task.successTolerance, "success: |y - l_stand| at the end, m");
    t.add("task.balance_seconds", &task.balanceSeconds,
          "success: standing on the feet alone for the last this many s");
    t.add("task.servo_kp", &task.servoKp,
          "servo stiffness of the lumped hip, knee and ankle pitch pairs, N m/rad");
    t.add("task.servo_kd", &task.servoKd,
          "servo damping (velocity-loop gain) of the same pairs, N m s/rad");
    t.addOptionalList("task.target_lower", &task.targetLower,
                      "lowest servo targets (hip, knee, ankle), rad; empty: the joint limits");
    t.addOptionalList("task.target_upper", &task.targetUpper,
                      "highest servo targets (hip, knee, ankle), rad; empty: the joint limits");
    t.add("task.perturb_joint_angle", &perturbation.jointAngle,
          "perturbed evaluation starts: +- rad on each start angle (hip, knee, ankle)");
    t.add("task.perturb_seat_height", &perturbation.seatHeight,
          "perturbed evaluation starts: +- m on the seat height");
    t.add("task.perturb_trunk_pitch", &perturbation.trunkPitch,
          "perturbed evaluation starts: +- rad on the start trunk pitch");
    t.add("task.perturb_push", &perturbation.pushForce,
          "perturbed evaluation starts: +- N, horizontal push on the trunk");
    t.add("task.perturb_push_start", &perturbation.pushStart,
          "perturbed evaluation starts: the push begins this many s into the trial");
    t.add("task.perturb_push_seconds", &perturbation.pushSeconds,
          "perturbed evaluation starts: the push lasts this many s");
    t.add("task.trajectory_every", &trajectoryEvery,
          "write the trajectory CSV of every Nth trial (0: none; first success and last always)");
    t.add("noise.sigma", &noise.lowPass.sigma, "low-pass noise: stationary sd, pre-squash units");
    t.add("noise.tau", &noise.lowPass.tau, "low-pass noise: filter time constant, s");
    t.add("noise.v0", &noise.v0,
          "value scaling (on when v1 > v0; off by default): full noise where V(s) <= v0");
    t.add("noise.v1", &noise.v1, "value scaling: noise times min_scale where V(s) >= v1");
    t.add("noise.min_scale", &noise.minScale, "value scaling: the smallest factor, in [0, 1]");
    settling.declare(t, /*perturbedCheckStarts=*/true);
    t.add("run.eval_perturbed", &perturbedEpisodes,
          "greedy episodes from perturbed starts (task.perturb_*) after learning and with "
          "--replay (0: none)");
    t.atLeast("run.eval_perturbed", 0);
  }

  /// Sets the task's control period and action bound from the agent's, their
  /// one owner (agent.dt; agent.u_max, within which eq. 1 keeps every action,
  /// and with which the task's clip guards its input). Throws
  /// std::invalid_argument unless agent.u_max is one value (the bound of
  /// every joint's target change).
  void bindTaskToAgent() {
    bindToAgent(agent, task.dt, task.uMax, "the largest target change per step of every joint");
  }

  /// Throws std::invalid_argument when a task.* parameter is bad or a model
  /// file cannot be read (naming its key).
  void validate() const {
    if (trajectoryEvery < 0)
      throw std::invalid_argument("task.trajectory_every must be >= 0, got " +
                                  std::to_string(trajectoryEvery));
    perturbation.validate();
    task.validate();
    requireReadableFile("task.model_file", task.robotUrdf);
    requireReadableFile("task.chair_file", task.chairUrdf);
  }

  /// The task of these parameters: bound to the agent (bindTaskToAgent),
  /// the model files' paths made absolute
  /// (resolvedModelPath, so config.yaml and the run identity name the files
  /// read), validate(), each file parsed (a bad one is named by its key).
  [[nodiscard]] StandUpTask makeTask() {
    bindTaskToAgent();
    task.robotUrdf = resolvedModelPath(task.robotUrdf);
    task.chairUrdf = resolvedModelPath(task.chairUrdf);
    validate();
    for (const auto& [key, path] : {std::pair{"task.model_file", &task.robotUrdf},
                                    std::pair{"task.chair_file", &task.chairUrdf}})
      (void)readModelFile(key, *path, [](const std::string& p) { return readUrdf(p); });
    return StandUpTask(task);
  }

  /// The files of the run identity (their content is hashed into it).
  [[nodiscard]] std::vector<std::string> modelFiles() const {
    return {task.robotUrdf, task.chairUrdf};
  }

  /// Validates the settling parameters, with the noise's (makeAgent calls it
  /// when it builds the agent, which builds the noise with agent.dt).
  void checkNoise() const { settling.validate(); }
};

}  // namespace aegsbfn::examples
