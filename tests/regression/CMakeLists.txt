# Regression tests built by the normal compiler (g++ in CI):
#  * test_fuzz_replay: every fuzz seed and crash input of tests/fuzz/ through
#    the harnesses' entry points (needs Simbody for the URDF reader, yaml-cpp
#    and CLI11 for the config loader of examples/common/);
#  * finite_math_guard*: docs/testing.md, the library refuses to compile
#    with -ffast-math / -ffinite-math-only, with its message.
if(TARGET aegsbfn::simbody)
  find_package(yaml-cpp REQUIRED)
  find_package(CLI11 REQUIRED)
  aegsbfn_add_test(test_fuzz_replay SOURCES test_fuzz_replay.cpp
                   LIBS aegsbfn::simbody yaml-cpp CLI11::CLI11 LABELS unit regression)
  target_include_directories(test_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz
                             ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(test_fuzz_replay PRIVATE
                             AEGSBFN_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
endif()

# S17: compile a translation unit that includes core/config.hpp with the
# compiler of this build; with -ffast-math it must fail with the guard's
# message, without it it must compile (so the first test cannot pass for an
# unrelated reason such as a wrong include path).
set(guard_tu ${CMAKE_CURRENT_SOURCE_DIR}/finite_math_guard.cpp)
set(guard_cmd ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include)
add_test(NAME finite_math_guard.refuses_ffast_math COMMAND ${guard_cmd} -ffast-math ${guard_tu})
add_test(NAME finite_math_guard.refuses_ffinite_math_only
         COMMAND ${guard_cmd} -ffinite-math-only ${guard_tu})
set_tests_properties(finite_math_guard.refuses_ffast_math finite_math_guard.refuses_ffinite_math_only
                     PROPERTIES WILL_FAIL ON LABELS unit-regression)
add_test(NAME finite_math_guard.message COMMAND ${guard_cmd} -ffast-math ${guard_tu})
set_tests_properties(finite_math_guard.message PROPERTIES LABELS unit-regression
                     PASS_REGULAR_EXPRESSION "aegsbfn: compiled with -ffast-math/-ffinite-math-only")
add_test(NAME finite_math_guard.compiles_without_it COMMAND ${guard_cmd} ${guard_tu})
set_tests_properties(finite_math_guard.compiles_without_it PROPERTIES LABELS unit-regression)
