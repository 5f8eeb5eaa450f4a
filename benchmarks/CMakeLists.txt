# Google Benchmark programs; results are reported in docs/benchmarks.md.
find_package(benchmark REQUIRED)

function(aegsbfn_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aegsbfn::aegsbfn aegsbfn_warnings benchmark::benchmark ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
endfunction()

file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists-*.cmake)
foreach(f ${_bench_sources})
  include(${f})
endforeach()
