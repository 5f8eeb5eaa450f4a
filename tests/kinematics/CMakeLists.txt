aegsbfn_add_test(test_kinematics
  SOURCES test_serial_chain.cpp test_singularity_robust_inverse.cpp test_position_ik_solver.cpp
  LABELS unit kinematics)
# EIGEN_RUNTIME_NO_MALLOC changes Eigen's inline functions: its own executable.
aegsbfn_add_test(test_kinematics_no_malloc
  SOURCES test_kinematics_no_malloc.cpp
  LABELS unit kinematics)
# The legs built from models/hoap1/hoap1.urdf need the Simbody-side reader.
if(TARGET aegsbfn::simbody)
  aegsbfn_add_test(test_kinematics_urdf
    SOURCES test_hoap1_urdf.cpp
    LIBS aegsbfn::simbody
    LABELS unit kinematics simbody)
endif()
