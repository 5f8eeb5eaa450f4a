# aegsbfn-maze with every allocation/elimination parameter at the paper's
# value (Kanoh & Itoh 2007, stand-up experiment): the program's defaults
# differ only in delta_max (0.1). Use with --growth ae or --growth a.
# docs/classic.md, "Maze", gives the measured comparison.
agent:
  delta_max: 0.5
  a_min: 0.4
  t_add: 1
  eta: 0.9
  xi_max: 5
  t_erase: 3
