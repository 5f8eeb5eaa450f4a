aegsbfn_add_test(test_core SOURCES test_dimension.cpp test_random.cpp test_version.cpp test_finite_math.cpp)
