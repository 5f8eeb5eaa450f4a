# aegsbfn-stamping --config examples/stamping/presets/tracking-waist-z.yaml
#
# tracking.yaml with the waist's height as a second action (ours, the
# chapter's future work: task.waist_z_action): u_z(t) = the change of the
# waist's height offset z, |u_z| <= 2.5 mm per step, z from -20 mm to 0
# (the crouch). The idle-foot clearance with and without it:
# docs/stamping.md, "The waist-z action".
task:
  reward_reference: template
  waist_z_action: true
