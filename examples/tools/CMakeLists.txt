# Figure and aggregation tools of the repeated experiments (docs/plotting.md).
# Header-only helpers in this folder; CLI11 for the command lines and
# nlohmann-json for reading the run files' JSON (json_value.hpp).
find_package(CLI11 CONFIG REQUIRED)

add_executable(aegsbfn-aggregate aggregate_main.cpp)
target_link_libraries(aegsbfn-aggregate PRIVATE aegsbfn::aegsbfn aegsbfn_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)

add_executable(aegsbfn-plot plot_main.cpp)
target_link_libraries(aegsbfn-plot PRIVATE aegsbfn::aegsbfn aegsbfn_warnings CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# The repetition runner of every learning program (the programs' folders
# add themselves as its dependencies).
add_executable(aegsbfn-runs runs.cpp)
target_link_libraries(aegsbfn-runs PRIVATE aegsbfn_examples_common aegsbfn_warnings)
if(TARGET aegsbfn-pendulum)
  add_dependencies(aegsbfn-runs aegsbfn-pendulum aegsbfn-mountaincar aegsbfn-swingup aegsbfn-maze)
endif()

# common/cli_numbers.hpp: numeric flags read by the config's number parser.
target_include_directories(aegsbfn-aggregate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(aegsbfn-plot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
