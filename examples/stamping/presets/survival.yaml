# aegsbfn-stamping --config examples/stamping/presets/survival.yaml
#
# A variant of the paper's set-up (not the paper's): the reward is the fall
# penalty alone (reward_weight 0: no cost for moving the waist) and the
# discount is 0.99 per 10 ms step, a horizon of about 1 s instead of the
# paper's 0.9 (about 0.1 s). The waist has to move over the support foot
# before the foot lifts, more than 0.1 s ahead of the fall it prevents.
# Seed 1: mean time to fall 1.70 s over trials 1-50, 2.81 s over trials
# 201-250 (docs/stamping.md).
noise:
  sigma: 0.3   # the default, pinned (the numbers above were measured with it)
task:
  reward_weight: 0
agent:
  gamma: 0.99
