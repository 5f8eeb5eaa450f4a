cmake_minimum_required(VERSION 3.21)
project(aegsbfn_subdir_consumer LANGUAGES CXX)
add_subdirectory(${AEGSBFN_SOURCE_DIR} aegsbfn)
include(${CMAKE_CURRENT_SOURCE_DIR}/../extract_readme_example.cmake)
aegsbfn_extract_readme_example(${AEGSBFN_README} ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
add_executable(aegsbfn_subdir_consumer ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
target_link_libraries(aegsbfn_subdir_consumer PRIVATE aegsbfn::aegsbfn)
# Stricter than the library's own flags: aegsbfn's headers must reach the
# consumer as system headers (today they hold -Wsign-conversion findings in
# network/detail/shifted_exp.hpp, so without SYSTEM this build fails).
target_compile_options(aegsbfn_subdir_consumer PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion
                       -Wshadow -Werror)
# As a subproject, aegsbfn must not build its tests, examples or benchmarks.
foreach(t test_core aegsbfn_catch_main)
  if(TARGET ${t})
    message(FATAL_ERROR "aegsbfn built '${t}' although it is not the top-level project")
  endif()
endforeach()
get_target_property(_aegsbfn_system aegsbfn SYSTEM)
if(NOT _aegsbfn_system)
  message(FATAL_ERROR "aegsbfn as a subproject must be a SYSTEM target (its headers are system headers for consumers)")
endif()
