# aegsbfn-standup --config examples/standup/presets/settle-lock.yaml
#
# The program's defaults with the success settling made a lock (ours): the
# greedy episode after every 25th trial still decides, but one that stands
# turns the exploration noise off (window 1, floor 0) until a greedy
# episode falls. Eq. 4's actor update is the TD error times that noise,
# so the actor's weights stay as they were when it stood. Measured on 10
# seeds (docs/reproducing.md, "Presets and variants").
noise:
  settle_window: 1
  settle_floor: 0
