# Kinematics benchmarks (included by benchmarks/CMakeLists.txt).
aegsbfn_add_benchmark(bench_kinematics SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_kinematics.cpp)
