aegsbfn_add_test(test_learning
  SOURCES test_one_step.cpp test_nonfinite.cpp test_noise.cpp test_params.cpp test_train.cpp
  test_actor_trace.cpp test_actor_weight_bound.cpp test_success_settling.cpp)

# act + learn must not touch the heap on fixed dimensions: Eigen's
# EIGEN_RUNTIME_NO_MALLOC check (made to throw here) plus a counting global
# operator new. -UNDEBUG keeps eigen_assert alive in Release builds.
aegsbfn_add_test(test_learning_no_malloc SOURCES test_no_malloc.cpp)
target_compile_definitions(test_learning_no_malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(test_learning_no_malloc PRIVATE -UNDEBUG)

# The examples of docs/learning.md, compiled and run.
include(${PROJECT_SOURCE_DIR}/tests/network/doc_examples.cmake)
aegsbfn_doc_examples(${CMAKE_CURRENT_BINARY_DIR}/test_learning_doc_examples.cpp
  ${PROJECT_SOURCE_DIR}/docs/learning.md)
aegsbfn_add_test(test_learning_docs SOURCES ${CMAKE_CURRENT_BINARY_DIR}/test_learning_doc_examples.cpp
  LABELS unit learning)
