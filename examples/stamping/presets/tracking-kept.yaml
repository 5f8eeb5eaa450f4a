# aegsbfn-stamping --config examples/stamping/presets/tracking-kept.yaml
#
# tracking-settled.yaml (the template-tracking reward, and the noise off
# while the greedy episode after every 10th trial stamps) with the stop
# rule (ours, not the paper's; examples/common/settling_run.hpp): learning
# ends once 10 greedy episodes in a row stamped the whole template. The
# 90 trials after the first of them run without noise, so 90 of the run's
# last 100 trials are the kept controller's, and the trials a full-length
# run would add after them cannot change a controller that eq. 4 no longer
# moves, only lose it (an elimination changes the actor). Results:
# docs/stamping.md, "Ending learning on a kept controller".
task:
  reward_reference: template
noise:
  settle_floor: 0
  settle_window: 1
  settle_greedy_every: 10
run:
  stop_when_kept: 10
