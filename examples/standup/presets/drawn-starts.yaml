# aegsbfn-standup --config examples/standup/presets/drawn-starts.yaml
#
# The program's defaults with drawn learning starts (ours, not the paper's):
# every learning trial starts from a seated posture drawn within the ranges
# of the perturbed evaluation starts (start angles +- 0.03 rad, seat height
# +- 3 mm, trunk pitch +- 0.03 rad), settled afresh; greedy evaluations
# start from the one nominal posture. It was measured with the soft
# settling of presets/settle-soft.yaml, which it sets; over 20 AE-GSBFN
# seeds x 3000 trials it does worse than that preset: the final greedy
# controller stands on 11 of 20 seeds (15) and 40 % of the perturbed starts
# stand (56 %) (docs/reproducing.md, "Which perturbation topples a kept
# controller").
task:
  start_draw_joint_angle: 0.03
  start_draw_seat_height: 0.003
  start_draw_trunk_pitch: 0.03
noise:
  settle_window: 4   # the soft settling it was measured with (settle-soft.yaml)
  settle_floor: 0.1
agent:
  actor_weight_bound: 0   # measured without the bound and the stop
run:
  stop_when_kept: 0
