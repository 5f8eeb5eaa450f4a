# The stand-up experiment (the paper's §4.1): aegsbfn-standup and the
# repetition runner aegsbfn-standup-runs. Needs the Simbody bridge.
if(NOT TARGET aegsbfn::simbody)
  return()
endif()

add_executable(aegsbfn-standup standup.cpp)
target_link_libraries(aegsbfn-standup PRIVATE aegsbfn_examples_common aegsbfn::simbody aegsbfn_warnings)
target_compile_definitions(aegsbfn-standup PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")

add_executable(aegsbfn-standup-runs standup_runs.cpp)
target_link_libraries(aegsbfn-standup-runs PRIVATE aegsbfn_examples_common aegsbfn_warnings)
add_dependencies(aegsbfn-standup-runs aegsbfn-standup)
