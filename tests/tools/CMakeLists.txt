# Tests of the figure and aggregation tools (examples/tools/). The fixture
# of run folders is tests/data/runs/ (made by make_fixture.sh). The program
# tests run the built aegsbfn-plot and aegsbfn-aggregate, so they need the
# examples.
if(NOT AEGSBFN_BUILD_EXAMPLES)
  return()
endif()

aegsbfn_add_test(test_tools
                 SOURCES test_tools_readers.cpp test_tools_figures.cpp test_tools_programs.cpp
                 LIBS nlohmann_json::nlohmann_json LABELS unit tools)
target_include_directories(test_tools PRIVATE ${PROJECT_SOURCE_DIR}/examples/tools
                                              ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_tools PRIVATE
  AEGSBFN_PLOT_EXE="$<TARGET_FILE:aegsbfn-plot>"
  AEGSBFN_AGGREGATE_EXE="$<TARGET_FILE:aegsbfn-aggregate>")
add_dependencies(test_tools aegsbfn-plot aegsbfn-aggregate)
