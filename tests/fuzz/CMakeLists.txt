# libFuzzer harnesses for every parser of outside input (docs/testing.md).
# Built with -DAEGSBFN_BUILD_FUZZERS=ON and clang only; .ci/run runs each for
# AEGSBFN_FUZZ_SECONDS on its seed corpus in corpus/<name>/. The same entry
# points (fuzz_entry_points.hpp) are replayed under g++ by
# tests/regression/test_fuzz_replay.cpp over corpus/ and regression/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "aegsbfn: AEGSBFN_BUILD_FUZZERS needs clang (libFuzzer); the harnesses are skipped")
  return()
endif()
if(NOT TARGET aegsbfn::simbody)
  message(WARNING "aegsbfn: the fuzz harnesses need Simbody (URDF reader); skipped")
  return()
endif()
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

foreach(harness checkpoint urdf config)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE aegsbfn::simbody yaml-cpp CLI11::CLI11 aegsbfn_warnings)
  target_include_directories(fuzz_${harness} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_compile_features(fuzz_${harness} PRIVATE cxx_std_20)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
