aegsbfn_add_test(test_kinematics
  SOURCES test_serial_chain.cpp
  LABELS unit kinematics)
