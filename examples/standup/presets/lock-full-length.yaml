# aegsbfn-standup --config examples/standup/presets/lock-full-length.yaml
#
# The program's defaults without the actor weight bound and without the
# stop rule: the lock (a greedy episode after every 25th trial, no noise
# while the last one stood) over all 3000 trials, eq. 4 unbounded. Over 20
# seeds x 2 methods the final greedy controller stands on 17 of 20 seeds
# with either method (AE-GSBFN not seeds 1, 2, 6, which never stand
# greedily), 85 % of the last 100 trials succeed, 53 % of the perturbed
# starts stand, and the experiment takes 85.3 M control steps
# (docs/reproducing.md, "Presets and variants").
agent:
  actor_weight_bound: 0   # eq. 4 unbounded
run:
  stop_when_kept: 0       # learn all run.trials
