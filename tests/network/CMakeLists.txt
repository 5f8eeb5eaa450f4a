# Tests of the network layer (GaussianSoftmaxNetwork, ShapeMatrix).
aegsbfn_add_test(test_network
  SOURCES test_shape_matrix.cpp test_network_oracle.cpp test_network_units.cpp
          test_network_bad_input.cpp test_shifted_exp.cpp
  LABELS unit network)

# Built with EIGEN_RUNTIME_NO_MALLOC (defined in the source, before Eigen).
aegsbfn_add_test(test_network_no_malloc SOURCES test_no_malloc.cpp LABELS unit network)
