aegsbfn_add_test(test_kinematics
  SOURCES test_serial_chain.cpp test_singularity_robust_inverse.cpp test_position_ik_solver.cpp
  LABELS unit kinematics)
