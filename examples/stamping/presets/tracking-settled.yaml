# aegsbfn-stamping --config examples/stamping/presets/tracking-settled.yaml
#
# The template-tracking reward (tracking.yaml) with greedy-gated success
# settling (ours, not the paper's; examples/common/settling_run.hpp): after
# every 10th trial one greedy episode, and the exploration noise is off
# (factor 0) while the last greedy episode stamped the whole template, on
# (factor 1) while it fell. Eq. 4's actor update is the noise times the TD
# error, so a controller that stamps stops being rewritten by its own
# exploration and the critic goes on learning; a greedy fall turns the
# exploration back on. Results: docs/stamping.md, "Keeping the controller".
task:
  reward_reference: template
noise:
  settle_floor: 0
  settle_window: 1
  settle_greedy_every: 10
