# aegsbfn-standup --config examples/standup/presets/drawn-checks.yaml
#
# presets/perturbed-checks.yaml (every greedy settling check adds 4
# episodes from perturbed starts drawn anew for it) with drawn learning
# starts: every learning trial starts from a seated posture drawn within
# the perturbed evaluation's ranges without the push (start angles +- 0.03
# rad, seat height +- 3 mm, trunk pitch +- 0.03 rad), settled afresh. The
# defaults' weight bound 3 and stop rule 5 stay. Measured on AE-GSBFN seeds
# 0-3 (docs/reproducing.md, "Perturbed check starts").
task:
  start_draw_joint_angle: 0.03
  start_draw_seat_height: 0.003
  start_draw_trunk_pitch: 0.03
noise:
  settle_check_starts: 4
