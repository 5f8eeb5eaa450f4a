# Learner step (act + learn), StateDim 8, ActionDim 3, 72 units per network.
aegsbfn_add_benchmark(bench_learning SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_learning.cpp)
