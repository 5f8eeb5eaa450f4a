# The stamping experiment (the paper's §4.2): aegsbfn-stamping (learning,
# --policy scripted/hold baselines, --replay) and aegsbfn-stamping-gait (the
# gait template generator). aegsbfn-stamping needs the Simbody bridge.
add_executable(aegsbfn-stamping-gait stamping_gait_main.cpp)
target_link_libraries(aegsbfn-stamping-gait PRIVATE aegsbfn_examples_common aegsbfn_warnings)

if(NOT TARGET aegsbfn::simbody)
  return()
endif()

add_executable(aegsbfn-stamping stamping.cpp)
target_link_libraries(aegsbfn-stamping PRIVATE aegsbfn_examples_common aegsbfn::simbody aegsbfn_warnings)
target_compile_definitions(aegsbfn-stamping PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
add_dependencies(aegsbfn-runs aegsbfn-stamping)
