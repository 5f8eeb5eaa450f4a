agent:
  gama: 0.9
run:
  growth: maybe
