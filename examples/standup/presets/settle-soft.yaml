# aegsbfn-standup --config examples/standup/presets/settle-soft.yaml
#
# The program's defaults with a soft success settling (ours): the greedy
# episode after every 25th trial still decides, but the noise is scaled by
# 1 - 0.9 S / 4, S the stands among the last 4 greedy episodes, so a
# controller that stands keeps a tenth of the exploration instead of none
# (the defaults: window 1, floor 0). Measured on 20 seeds x 2 methods
# (docs/reproducing.md, "Presets and variants"): the final greedy
# controller stands on 15 of 20 seeds with either method.
noise:
  settle_window: 4
  settle_floor: 0.1
agent:
  actor_weight_bound: 0   # measured without the bound and the stop
run:
  stop_when_kept: 0
