# aegsbfn-standup --config examples/standup/presets/perturbed-checks.yaml
#
# The program's defaults with perturbed check starts (ours, not the
# paper's): every greedy settling check (after every 25th trial) is the
# episode from the learning start followed by 4 episodes from perturbed
# starts drawn anew for that check, within the perturbed evaluation's
# ranges (task.perturb_*), from a stream apart from the evaluation's.
# Each episode is one outcome of the settling, so the noise scale after a
# check is the share of its 5 episodes that fell (window 1 check, floor 0),
# and the stop rule (5) needs 5 checks in a row, 25 episodes, that all
# stood. Learning trials still start from the one settled posture.
# Measured on AE-GSBFN seeds 0-3 (docs/reproducing.md, "Perturbed check
# starts").
noise:
  settle_check_starts: 4
