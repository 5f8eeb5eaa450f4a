# a classic-program config: run and agent sections
run:
  seed: 7
  trials: 200
  growth: ae
  eval: 5
agent:
  gamma: 0.98
  alpha: 0.1
  beta: 0.02
  lambda: 0.6
  dt: 0.05
  u_max: [2.0]
  actor_shape: [1.0, 0.25]
  critic_shape: [1.0, 0.25]
  delta_max: 0.5
  a_min: 0.4
  t_add: 1
  eta: 0.9
  xi_max: 5
  t_erase: 3
  max_units: 5000
  grid_lower: [-3.14159, -8]
  grid_upper: [3.14159, 8]
  grid_counts: [9, 9]
