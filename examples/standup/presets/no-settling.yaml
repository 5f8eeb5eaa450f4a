# aegsbfn-standup --config examples/standup/presets/no-settling.yaml
#
# The program's defaults without the success settling of the exploration,
# the actor weight bound and the stop rule: the paper's learner exactly (eqs. 1-13 with the chapter's parameters),
# on the defaults' model, start, servo gains, target range and
# value-scaled noise. Over 20 seeds x 3000 trials AE-GSBFN stands up on 19
# of 20 seeds (median first success at trial 531) but does not keep it:
# 13 % of the last 100 trials succeed, and the final greedy controller of
# the README's seed 0 falls (docs/reproducing.md, "Presets and variants").
noise:
  settle_floor: 1   # off: the noise is never scaled by the greedy successes
agent:
  actor_weight_bound: 0   # eq. 4 unbounded, as the paper has it
run:
  stop_when_kept: 0       # no greedy episodes to count: the run learns its run.trials
