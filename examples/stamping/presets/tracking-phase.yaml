# aegsbfn-stamping --config examples/stamping/presets/tracking-phase.yaml
#
# A variant of the paper's set-up (not the paper's): the template-tracking
# reward of tracking.yaml, and a state that adds the template's gait phase
# as its sin and cos (22-D instead of eq. 20's 20-D), so that the actor can
# tell the instant before a lift from the one after a step, where the
# template moves the waist opposite ways. The shapes default to the paper's
# M = diag(2.0, 1.1) x 10 and 4.0 for each phase entry (docs/stamping.md,
# "With the gait phase").
task:
  reward_reference: template
  observe_phase: true
