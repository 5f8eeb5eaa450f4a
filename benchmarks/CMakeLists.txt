# Google Benchmark programs; results are reported in docs/benchmarks.md.
find_package(benchmark REQUIRED)

# Opt-in: a twin of each benchmark named in AEGSBFN_BENCHMARK_NATIVE_TARGETS,
# called <name>_native and compiled with -march=native (only that executable;
# the library's INTERFACE flags and every other target are unchanged). For
# the second column of docs/benchmarks.md; the binaries run only on machines
# like the one that built them.
option(AEGSBFN_BENCHMARK_NATIVE "Also build <benchmark>_native twins with -march=native" OFF)
set(AEGSBFN_BENCHMARK_NATIVE_TARGETS "bench_network;bench_learning"
    CACHE STRING "Benchmarks that get a -march=native twin when AEGSBFN_BENCHMARK_NATIVE is ON")
if(AEGSBFN_BENCHMARK_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native AEGSBFN_HAVE_MARCH_NATIVE)
  if(NOT AEGSBFN_HAVE_MARCH_NATIVE)
    message(FATAL_ERROR "AEGSBFN_BENCHMARK_NATIVE: the compiler does not accept -march=native")
  endif()
endif()

function(aegsbfn_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(targets ${name})
  if(AEGSBFN_BENCHMARK_NATIVE AND name IN_LIST AEGSBFN_BENCHMARK_NATIVE_TARGETS)
    list(APPEND targets ${name}_native)
  endif()
  foreach(target ${targets})
    add_executable(${target} ${ARG_SOURCES})
    target_link_libraries(${target} PRIVATE aegsbfn::aegsbfn aegsbfn_warnings benchmark::benchmark ${ARG_LIBS})
    target_compile_definitions(${target} PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
  endforeach()
  if(${name}_native IN_LIST targets)
    target_compile_options(${name}_native PRIVATE -march=native)
    # g++ 12 reports false "may be used uninitialized" warnings inside its own
    # AVX-512 intrinsics headers when Eigen's packets are inlined.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${name}_native PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()

file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-*.cmake)
foreach(f ${_bench_sources})
  include(${f})
endforeach()
