# Tests of the hardware layer (Eigen and POSIX only).
find_package(Threads REQUIRED)
aegsbfn_add_test(test_hardware
  SOURCES test_loopback_joints.cpp test_safety_guard.cpp test_control_loop.cpp
  test_fault_soak.cpp test_dynamixel.cpp
  LIBS Threads::Threads
  LABELS unit hardware)

# The guarded control period must not touch the heap: Eigen's
# EIGEN_RUNTIME_NO_MALLOC check (made to throw) plus a counting operator new;
# its own executable because the macro changes Eigen's inline functions.
aegsbfn_add_test(test_hardware_no_malloc SOURCES test_no_malloc.cpp LABELS unit hardware)
target_compile_definitions(test_hardware_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_hardware_no_malloc PRIVATE -UNDEBUG)

# The examples of docs/hardware.md, compiled and run.
include(${PROJECT_SOURCE_DIR}/tests/network/doc_examples.cmake)
aegsbfn_doc_examples(${CMAKE_CURRENT_BINARY_DIR}/test_hardware_doc_examples.cpp
  ${PROJECT_SOURCE_DIR}/docs/hardware.md)
aegsbfn_add_test(test_hardware_docs SOURCES ${CMAKE_CURRENT_BINARY_DIR}/test_hardware_doc_examples.cpp
  LIBS Threads::Threads LABELS unit hardware)

# aegsbfn-servo-sim run as a child process (when the examples are built).
if(AEGSBFN_BUILD_EXAMPLES)
  aegsbfn_add_test(test_servo_sim_program SOURCES test_servo_sim_program.cpp
    LIBS Threads::Threads LABELS unit hardware)
  target_compile_definitions(test_servo_sim_program PRIVATE
    AEGSBFN_SERVO_SIM="$<TARGET_FILE:aegsbfn-servo-sim>")
  add_dependencies(test_servo_sim_program aegsbfn-servo-sim)
endif()

# aegsbfn-run on the plant in-process, the loopback and aegsbfn-servo-sim,
# with a checkpoint that aegsbfn-standup trains in the test.
if(AEGSBFN_BUILD_EXAMPLES AND TARGET aegsbfn::simbody)
  aegsbfn_add_test(test_run_program SOURCES test_run_program.cpp
    LIBS aegsbfn_examples_common aegsbfn::simbody LABELS unit hardware simbody)
  target_include_directories(test_run_program PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(test_run_program PRIVATE
    AEGSBFN_RUN_EXE="$<TARGET_FILE:aegsbfn-run>"
    AEGSBFN_STANDUP_EXE="$<TARGET_FILE:aegsbfn-standup>"
    AEGSBFN_SERVO_SIM="$<TARGET_FILE:aegsbfn-servo-sim>")
  add_dependencies(test_run_program aegsbfn-run aegsbfn-standup aegsbfn-servo-sim)
endif()
