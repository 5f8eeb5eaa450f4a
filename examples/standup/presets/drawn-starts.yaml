# aegsbfn-standup --config examples/standup/presets/drawn-starts.yaml
#
# The program's defaults with drawn learning starts (ours, not the paper's):
# every learning trial starts from a seated posture drawn within the ranges
# of the perturbed evaluation starts (start angles +- 0.03 rad, seat height
# +- 3 mm, trunk pitch +- 0.03 rad), settled afresh; greedy evaluations
# start from the one nominal posture. Over 20 AE-GSBFN seeds x 3000 trials
# it does worse than the defaults: the final greedy controller stands on 11
# of 20 seeds (15) and 40 % of the perturbed starts stand (56 %)
# (docs/reproducing.md, "Which perturbation topples a kept controller").
task:
  start_draw_joint_angle: 0.03
  start_draw_seat_height: 0.003
  start_draw_trunk_pitch: 0.03
