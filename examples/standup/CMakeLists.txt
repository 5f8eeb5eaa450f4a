# The stand-up experiment (the paper's §4.1): aegsbfn-standup (repeated by
# examples/tools' aegsbfn-runs). Needs the Simbody bridge.
if(NOT TARGET aegsbfn::simbody)
  return()
endif()

add_executable(aegsbfn-standup standup.cpp)
target_link_libraries(aegsbfn-standup PRIVATE aegsbfn_examples_common aegsbfn::simbody aegsbfn_warnings)
target_compile_definitions(aegsbfn-standup PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
add_dependencies(aegsbfn-runs aegsbfn-standup)
