# Tests of the figure and aggregation tools (examples/tools/). The fixture
# of run folders is tests/data/runs/ (made by make_fixture.sh). The program
# tests run the built aegsbfn-plot and aegsbfn-aggregate, so they need the
# examples.
if(NOT AEGSBFN_BUILD_EXAMPLES)
  return()
endif()

# The front-view tests read the HOAP-1 URDF, which needs the Simbody bridge.
set(_tools_sources test_tools_readers.cpp test_tools_figures.cpp test_tools_programs.cpp
                   test_tools_stamping.cpp)
set(_tools_libs nlohmann_json::nlohmann_json)
if(TARGET aegsbfn::simbody)
  list(APPEND _tools_sources test_tools_front.cpp)
  list(APPEND _tools_libs aegsbfn::simbody)
endif()
aegsbfn_add_test(test_tools SOURCES ${_tools_sources} LIBS ${_tools_libs} LABELS unit tools)
target_include_directories(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/examples/tools
                                              ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_tools PRIVATE
  AEGSBFN_PLOT_EXE="$<TARGET_FILE:aegsbfn-plot>"
  AEGSBFN_AGGREGATE_EXE="$<TARGET_FILE:aegsbfn-aggregate>")
add_dependencies(test_tools aegsbfn-plot aegsbfn-aggregate)
