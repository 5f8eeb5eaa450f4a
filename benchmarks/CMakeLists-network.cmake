# Network layer: GaussianSoftmaxNetwork::evaluate (docs/benchmarks.md, "## Network").
aegsbfn_add_benchmark(bench_network SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_network.cpp)
