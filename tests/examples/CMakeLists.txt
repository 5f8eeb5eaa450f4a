# Tests of the example programs' tasks and shared front end.
if(NOT AEGSBFN_BUILD_EXAMPLES)
  return()
endif()

aegsbfn_add_test(test_classic_tasks SOURCES test_classic_tasks.cpp)
target_include_directories(test_classic_tasks PRIVATE ${PROJECT_SOURCE_DIR}/examples)
