# Unit tests (Catch2 v2). Each area adds its own executable through
# aegsbfn_add_test(); every TEST_CASE becomes one CTest test.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(aegsbfn_catch_main STATIC support/catch_main.cpp)
target_link_libraries(aegsbfn_catch_main PUBLIC Catch2::Catch2)
target_compile_features(aegsbfn_catch_main PUBLIC cxx_std_20)

# aegsbfn_add_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
function(aegsbfn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aegsbfn::aegsbfn aegsbfn_catch_main aegsbfn_warnings ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  # g++ 12 reports false "may be used uninitialized" warnings inside Eigen's
  # SSE reductions for 1-entry vectors (Eigen/src/Core/Redux.h); the
  # project's own code is still checked by every other warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${name} PRIVATE -Wno-maybe-uninitialized)
  endif()
  target_compile_definitions(${name} PRIVATE
    AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}"
    AEGSBFN_TEST_DATA_DIR="${CMAKE_CURRENT_FUNCTION_LIST_DIR}/data"
    AEGSBFN_PROJECT_VERSION="${PROJECT_VERSION}")
  # Catch's test discovery passes properties through a flattened list, so a
  # test can carry only one label: the given labels are joined with '-'
  # ("unit-simbody"). ctest -L/-LE match labels as regular expressions, so
  # `-L simbody` and `-LE long` still select by any part.
  # Default labels: unit and the area (the folder the call comes from), so
  # that `ctest -L learning` selects every test of tests/learning/.
  get_filename_component(area "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
  set(labels unit ${area})
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  list(JOIN labels "-" label)
  catch_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${label}")
endfunction()

# catch_discover_tests splits a test name at ';' (a CMake list separator):
# such a test is registered under a truncated name that matches no test
# case, so CTest "passes" it without running anything. Names must not hold
# one; this check reads each TEST_CASE's name, string literals continued
# over several lines included, and fails printing the part that holds one.
add_test(NAME "test names hold no ';'"
         COMMAND sh -c "! grep -rPzo --include=*.cpp 'TEST_CASE\\(\\s*(?:\"[^\"\\n]*\"\\s*)+' '${CMAKE_CURRENT_SOURCE_DIR}' | tr '\\0' '\\n' | grep ';'")
set_tests_properties("test names hold no ';'" PROPERTIES LABELS unit-lint)

add_subdirectory(core)
foreach(area network growth learning io kinematics hardware simbody examples tools regression packaging)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

if(AEGSBFN_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
