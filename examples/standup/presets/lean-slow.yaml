# aegsbfn-standup --config examples/standup/presets/lean-slow.yaml
#
# A leaned start with the plant's own servo gains and full target range: it
# stands up and keeps its balance on 3 of 20 seeds within 3000 trials
# (seeds 0, 1, 11: first successes at trials 2824, 2184, 2444); A-GSBFN on
# 0 of 20, with about twice the actor units (251 vs 128 on average). The
# program's defaults do better (19 of 20). Per seed, the commands and the
# variants of this preset: docs/reproducing.md, "Presets and variants".
# The paper's learner and parameters (gamma 0.9, alpha 0.1, beta 0.02,
# lambda 0.6, the paper's growth parameters) with four changes, none of
# them the paper's:
# - a leaned seated start: hip -2.0 rad, knee 110 deg, ankle -0.44 rad (the
#   scripted stand-up's first second done; it sits still with constant
#   targets);
# - half the action bound, u_max = pi/72 rad per 10 ms step (the scripted
#   stand-up needs 0.011): slower rises that do not topple;
# - low-pass noise sigma 0.6 (instead of 1.0; with the halved u_max about
#   the target motion of sigma 0.3 at pi/36);
# - the noise scaled down where the critic's value is high (v0 -6: full
#   noise at about the seated value, v1 -1: a tenth of it at about the
#   standing value), so that a robot that is up is not pushed over by its
#   own exploration.
agent:
  u_max: [0.04363323129985824]
  actor_weight_bound: 0   # eq. 4 unbounded, as the paper has it
task:
  servo_kp: [40, 40, 30]   # the plant's gains and full target range
  servo_kd: [1, 1, 0.5]
  target_lower: []
  target_upper: []
  start_angles: [-2.0, 1.9198622, -0.44]
  start_target_offset: [0, 0, 0]   # targets = the start posture
noise:
  sigma: 0.6
  v0: -6
  v1: -1
  min_scale: 0.1
  settle_floor: 1   # no success settling: the rows above were measured without it
run:
  stop_when_kept: 0       # no greedy episodes to count: the run learns its run.trials
