# Hardware benchmarks (included by benchmarks/CMakeLists.txt): the guarded
# control period and a Dynamixel Sync Write + Sync Read cycle against the
# simulated servo chain.
find_package(Threads REQUIRED)
aegsbfn_add_benchmark(bench_hardware SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_hardware.cpp
                      LIBS Threads::Threads)
