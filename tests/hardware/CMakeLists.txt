# Tests of the hardware layer (Eigen only).
aegsbfn_add_test(test_hardware SOURCES test_loopback_joints.cpp LABELS unit hardware)
