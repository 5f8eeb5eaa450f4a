# Figure and aggregation tools of the repeated experiments (docs/plotting.md).
# Header-only helpers in this folder; no dependency beyond CLI11.
find_package(CLI11 CONFIG REQUIRED)

add_executable(aegsbfn-aggregate aggregate_main.cpp)
target_link_libraries(aegsbfn-aggregate PRIVATE aegsbfn::aegsbfn aegsbfn_warnings CLI11::CLI11)

add_executable(aegsbfn-plot plot_main.cpp)
target_link_libraries(aegsbfn-plot PRIVATE aegsbfn::aegsbfn aegsbfn_warnings CLI11::CLI11)

# The tests of these tools live in tests/tools/. tests/CMakeLists.txt does not
# list a "tools" area yet, so add them from here until it does (the test
# folder marks itself as added through a global property).
get_property(_aegsbfn_tools_tests GLOBAL PROPERTY AEGSBFN_TOOLS_TESTS_ADDED)
if(AEGSBFN_BUILD_TESTS AND NOT _aegsbfn_tools_tests
   AND EXISTS ${PROJECT_SOURCE_DIR}/tests/tools/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/tools ${PROJECT_BINARY_DIR}/tests/tools)
endif()
