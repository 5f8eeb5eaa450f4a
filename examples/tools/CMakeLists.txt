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
# The front view of a 3-D trajectory reads the robot's URDF with the library's
# reader, which parses XML with Simbody's SimTK::Xml.
target_compile_definitions(aegsbfn-plot PRIVATE
  AEGSBFN_PLOT_MODEL_FILE="${AEGSBFN_MODEL_DIR}/hoap1/hoap1.urdf")
if(TARGET aegsbfn::simbody)
  target_link_libraries(aegsbfn-plot PRIVATE aegsbfn::simbody)
  target_compile_definitions(aegsbfn-plot PRIVATE AEGSBFN_PLOT_HAVE_URDF)
endif()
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
