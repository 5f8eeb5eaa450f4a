# aegsbfn-standup --config examples/standup/presets/lean-start.yaml
#
# NOT a working stand-up preset (0 successes in 3000 trials on seeds 0-2;
# presets/lean-slow.yaml stands up on 3 of 20 seeds): kept for comparison.
# The paper's learner and parameters, with two changes:
# - a leaned seated start: hip -2.0 rad, knee 110 deg, ankle -0.44 rad (the
#   scripted stand-up's first second done; it sits still with constant
#   targets, and the script's extension from it stands);
# - gentler exploration: low-pass noise sigma 0.3 instead of 1.0.
# With it the robot learns to rise (mean highest chest 0.34 m by trial ~1200
# on seeds 0 and 2; standing is 0.351 m) but falls about 1 s into every
# trial: the paper's second stage, not its third. Seed 1 stops rising and
# falls backward. AE-GSBFN actor units at trial 3000, seed 0: 158 (A-GSBFN
# 373). Commands: docs/reproducing.md, "Presets and variants".
task:
  servo_kp: [40, 40, 30]   # the plant's gains and full target range
  servo_kd: [1, 1, 0.5]
  target_lower: []
  target_upper: []
  start_angles: [-2.0, 1.9198622, -0.44]
  start_target_offset: [0, 0, 0]   # targets = the start posture
noise:
  sigma: 0.3
  v0: 0
  v1: 0
  min_scale: 0
  settle_floor: 1   # no success settling: the rows above were measured without it
agent:
  actor_weight_bound: 0   # eq. 4 unbounded, as the paper has it
run:
  stop_when_kept: 0       # no greedy episodes to count: the run learns its run.trials
