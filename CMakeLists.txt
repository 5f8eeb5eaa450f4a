cmake_minimum_required(VERSION 3.21)
project(aegsbfn VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Actor-critic learning with allocated/eliminated Gaussian softmax basis functions (AE-GSBFN)")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, examples and benchmarks are built by default only when aegsbfn is the
# top-level project, so that add_subdirectory() users get just the targets.
option(AEGSBFN_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(AEGSBFN_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(AEGSBFN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(AEGSBFN_BUILD_FUZZERS "Build the libFuzzer harnesses (clang only)" OFF)
option(AEGSBFN_WITH_SIMBODY "Provide the aegsbfn::simbody bridge target" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---------------------------------------------------------------- core target
add_library(aegsbfn INTERFACE)
add_library(aegsbfn::aegsbfn ALIAS aegsbfn)
target_include_directories(aegsbfn INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_include_directories(aegsbfn SYSTEM INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# For consumers the library's headers are system headers: their warning flags
# (-Wconversion, -Wshadow, ...) apply to their code, not to ours. The
# installed package gets this from SYSTEM above; an add_subdirectory() user
# from the target's SYSTEM property (CMake >= 3.25). The project's own
# targets still see the headers as ordinary ones and warn on them.
if(NOT PROJECT_IS_TOP_LEVEL AND CMAKE_VERSION VERSION_GREATER_EQUAL 3.25)
  set_target_properties(aegsbfn PROPERTIES SYSTEM ON)
endif()
target_compile_features(aegsbfn INTERFACE cxx_std_20)
target_link_libraries(aegsbfn INTERFACE Eigen3::Eigen)
set_target_properties(aegsbfn PROPERTIES EXPORT_NAME aegsbfn)

# ------------------------------------------------------- simbody bridge target
# Header-only as well. Debian's Simbody 3.7 was built without NDEBUG and its
# State classes change layout with it, so every translation unit that sees a
# Simbody header must be compiled without NDEBUG: the target carries -UNDEBUG
# to its users (docs/simulation.md explains the choice).
if(AEGSBFN_WITH_SIMBODY)
  find_package(Simbody 3.7 CONFIG)
  if(Simbody_FOUND)
    add_library(aegsbfn_simbody INTERFACE)
    add_library(aegsbfn::simbody ALIAS aegsbfn_simbody)
    target_link_libraries(aegsbfn_simbody INTERFACE aegsbfn SimTKsimbody)
    target_compile_options(aegsbfn_simbody INTERFACE -UNDEBUG)
    set_target_properties(aegsbfn_simbody PROPERTIES EXPORT_NAME simbody)
    set(AEGSBFN_HAVE_SIMBODY ON)
  else()
    message(STATUS "aegsbfn: Simbody not found; the aegsbfn::simbody bridge and HOAP-1 examples are skipped")
    set(AEGSBFN_HAVE_SIMBODY OFF)
  endif()
endif()

# Warnings for the project's own targets only (never added globally).
add_library(aegsbfn_warnings INTERFACE)
target_compile_options(aegsbfn_warnings INTERFACE -Wall -Wextra -Wpedantic)

set(AEGSBFN_MODEL_DIR "${PROJECT_SOURCE_DIR}/models")

# ------------------------------------------------------------------- install
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_aegsbfn_export_targets aegsbfn)
if(AEGSBFN_HAVE_SIMBODY)
  list(APPEND _aegsbfn_export_targets aegsbfn_simbody)
endif()
install(TARGETS ${_aegsbfn_export_targets} EXPORT aegsbfnTargets)
install(EXPORT aegsbfnTargets NAMESPACE aegsbfn::
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/aegsbfn)
configure_package_config_file(cmake/aegsbfnConfig.cmake.in
  ${PROJECT_BINARY_DIR}/aegsbfnConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/aegsbfn)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aegsbfnConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/aegsbfnConfig.cmake
              ${PROJECT_BINARY_DIR}/aegsbfnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cmake/aegsbfn)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/aegsbfn/models)

# -------------------------------------------------------------- subprojects
# The example-only dependencies are found here, at the top, so that their
# imported targets are visible to examples/ and to the tests that link the
# examples' shared front end.
if(AEGSBFN_BUILD_EXAMPLES)
  find_package(yaml-cpp REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(nlohmann_json 3.11 CONFIG REQUIRED)
endif()
if(AEGSBFN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(AEGSBFN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(AEGSBFN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
