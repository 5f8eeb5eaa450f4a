# Simbody plant speed and accuracy (docs/benchmarks.md, section "Simulation").
if(TARGET aegsbfn::simbody)
  aegsbfn_add_benchmark(bench_plant SOURCES bench_plant.cpp LIBS aegsbfn::simbody)
endif()
