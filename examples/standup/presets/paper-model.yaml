# aegsbfn-standup --config examples/standup/presets/paper-model.yaml
#
# The plain model: the paper's learner and parameters with everything the
# chapter leaves open set as simply as possible (StandUpParams{}):
# - the plant's own servo gains (kp 40 / 40 / 30 N m/rad, kd 1 / 1 / 0.5 for
#   the lumped hip, knee and ankle pairs) and the full joint ranges;
# - the seated start with the feet drawn back (hip -90 deg, knee 110 deg,
#   ankle -20 deg), trunk upright, targets equal to the posture;
# - low-pass Gaussian noise sigma 1.0 (pre-squash), tau 0.1 s, not scaled.
# With it neither method stands up on this model: 0 of 20 seeds each within
# 3000 trials; actor units at trial 3000 AE-GSBFN 859 +- 311 vs A-GSBFN
# 1382 +- 296 (docs/reproducing.md, "Presets and variants").
task:
  start_angles: [-1.5707963267948966, 1.9198621771937625, -0.3490658503988659]
  start_target_offset: [0, 0, 0]   # targets = the start posture
  servo_kp: [40, 40, 30]
  servo_kd: [1, 1, 0.5]
  target_lower: []
  target_upper: []
noise:
  sigma: 1.0
  v0: 0
  v1: 0
  min_scale: 0
  settle_floor: 1   # no success settling: the rows above were measured without it
agent:
  actor_weight_bound: 0   # eq. 4 unbounded, as the paper has it
run:
  stop_when_kept: 0       # no greedy episodes to count: the run learns its run.trials
