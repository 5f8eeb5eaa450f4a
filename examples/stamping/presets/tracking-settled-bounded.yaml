# aegsbfn-stamping --config examples/stamping/presets/tracking-settled-bounded.yaml
#
# tracking-settled.yaml (the template-tracking reward and greedy-gated
# success settling) with the opt-in bound on the actor's weights (ours, not
# the paper's; GullapalliParams::weightBound): every update clips the
# actor's weights to [-3, 3], so the pre-squash output stays within 3 and
# the greedy step within u_max g(3) = 0.905 u_max = 2.26 mm (the template
# moves the waist up to 2.38 mm per step; a bound of 2, 1.9 mm, loses
# controllers). Without a bound, on seven of twenty seeds the actor drives
# the squash into its flat tails, where the exploration noise no longer
# changes the action and eq. 4 cannot undo the weights; those runs
# collapse to falls within 1 s. Results:
# docs/stamping.md, "Bounding the actor's weights".
task:
  reward_reference: template
agent:
  actor_weight_bound: 3
noise:
  settle_floor: 0
  settle_window: 1
  settle_greedy_every: 10
