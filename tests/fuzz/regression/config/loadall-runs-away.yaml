# 9
  xi_max: 5
  t_erase: 3
  max_units: 50лллллллллллллллллллллллллллллл]
  grid_upper: [3.14159, 8]
  grimin: 0.4
  t_add: 1
 ,eta: 0# a classic-prograЬЬЬ 500i0
  grid_lowerd_lh: