# Tests of the growth layer (NoGrowth + placeGrid, AGsbfnGrowth, AeGsbfnGrowth)
# and the compiled examples of docs/network.md, docs/growth.md, docs/concepts.md.
include(${CMAKE_CURRENT_SOURCE_DIR}/../network/doc_examples.cmake)
aegsbfn_doc_examples(${CMAKE_CURRENT_BINARY_DIR}/test_doc_examples.cpp
  ${PROJECT_SOURCE_DIR}/docs/network.md ${PROJECT_SOURCE_DIR}/docs/growth.md
  ${PROJECT_SOURCE_DIR}/docs/concepts.md)
aegsbfn_add_test(test_growth
  SOURCES test_a_gsbfn.cpp test_ae_gsbfn.cpp test_no_growth.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/test_doc_examples.cpp
  LABELS unit growth)
