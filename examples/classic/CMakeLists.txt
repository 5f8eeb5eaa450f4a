# Classic control tasks and their learning programs, plus the shared
# learning-program front end (examples/common/) that every learning program
# of the project links: aegsbfn_examples_common.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

add_library(aegsbfn_examples_common INTERFACE)
target_include_directories(aegsbfn_examples_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(aegsbfn_examples_common INTERFACE aegsbfn::aegsbfn yaml-cpp CLI11::CLI11)

foreach(prog pendulum mountaincar swingup maze)
  add_executable(aegsbfn-${prog} ${prog}.cpp)
  target_link_libraries(aegsbfn-${prog} PRIVATE aegsbfn_examples_common aegsbfn_warnings)
endforeach()
