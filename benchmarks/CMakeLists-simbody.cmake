# Simbody plant speed and accuracy (docs/benchmarks.md, section "Simulation").
if(TARGET aegsbfn::simbody)
  aegsbfn_add_benchmark(bench_plant SOURCES bench_plant.cpp LIBS aegsbfn::simbody)
endif()
# Simbody vs MuJoCo on the sagittal plant, one run (optional: only when
# MuJoCo is installed, e.g. Debian libmujoco-dev). Found by header and
# library, not find_package(mujoco): Debian's imported target lists a
# non-existent include directory (/usr/include/libqhull_r/), which makes
# CMake's generate step fail.
if(TARGET aegsbfn::simbody)
  find_path(AEGSBFN_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(AEGSBFN_MUJOCO_LIBRARY mujoco)
  if(AEGSBFN_MUJOCO_INCLUDE_DIR AND AEGSBFN_MUJOCO_LIBRARY)
    aegsbfn_add_benchmark(bench_mujoco SOURCES bench_mujoco.cpp LIBS aegsbfn::simbody ${AEGSBFN_MUJOCO_LIBRARY})
    target_include_directories(bench_mujoco SYSTEM PRIVATE ${AEGSBFN_MUJOCO_INCLUDE_DIR})
  endif()
endif()
