# Tests of the example programs' tasks and shared front end.
if(NOT AEGSBFN_BUILD_EXAMPLES)
  return()
endif()

aegsbfn_add_test(test_classic_tasks SOURCES test_classic_tasks.cpp)
target_include_directories(test_classic_tasks PRIVATE ${PROJECT_SOURCE_DIR}/examples)

aegsbfn_add_test(test_learning_programs SOURCES test_learning_programs.cpp
                 LIBS aegsbfn_examples_common)
target_compile_definitions(test_learning_programs PRIVATE
  AEGSBFN_PENDULUM_EXE="$<TARGET_FILE:aegsbfn-pendulum>"
  AEGSBFN_MOUNTAINCAR_EXE="$<TARGET_FILE:aegsbfn-mountaincar>")
add_dependencies(test_learning_programs aegsbfn-pendulum aegsbfn-mountaincar)

aegsbfn_add_test(test_run_folder SOURCES test_run_folder.cpp LIBS aegsbfn_examples_common)
target_compile_definitions(test_run_folder PRIVATE
  AEGSBFN_PENDULUM_EXE="$<TARGET_FILE:aegsbfn-pendulum>"
  AEGSBFN_MOUNTAINCAR_EXE="$<TARGET_FILE:aegsbfn-mountaincar>"
  AEGSBFN_SWINGUP_EXE="$<TARGET_FILE:aegsbfn-swingup>"
  AEGSBFN_MAZE_EXE="$<TARGET_FILE:aegsbfn-maze>")
add_dependencies(test_run_folder aegsbfn-pendulum aegsbfn-mountaincar aegsbfn-swingup aegsbfn-maze)
if(TARGET aegsbfn::simbody)
  target_compile_definitions(test_run_folder PRIVATE
    AEGSBFN_STANDUP_EXE="$<TARGET_FILE:aegsbfn-standup>"
    AEGSBFN_STAMPING_EXE="$<TARGET_FILE:aegsbfn-stamping>")
  add_dependencies(test_run_folder aegsbfn-standup aegsbfn-stamping)
endif()

if(TARGET aegsbfn::simbody)
  aegsbfn_add_test(test_standup SOURCES test_standup.cpp
                   LIBS aegsbfn_examples_common aegsbfn::simbody LABELS unit simbody)
  target_include_directories(test_standup PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(test_standup PRIVATE
    AEGSBFN_STANDUP_EXE="$<TARGET_FILE:aegsbfn-standup>"
    AEGSBFN_RUNS_EXE="$<TARGET_FILE:aegsbfn-runs>")
  add_dependencies(test_standup aegsbfn-standup aegsbfn-runs)
  aegsbfn_add_test(test_stamping SOURCES test_stamping.cpp
                   LIBS aegsbfn_examples_common aegsbfn::simbody LABELS unit simbody)
  target_include_directories(test_stamping PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_compile_definitions(test_stamping PRIVATE
    AEGSBFN_STAMPING_EXE="$<TARGET_FILE:aegsbfn-stamping>"
    AEGSBFN_RUNS_EXE="$<TARGET_FILE:aegsbfn-runs>")
  add_dependencies(test_stamping aegsbfn-stamping aegsbfn-runs)
  aegsbfn_add_test(test_stamping_learning SOURCES test_stamping_learning.cpp LABELS long examples simbody)
  target_compile_definitions(test_stamping_learning PRIVATE AEGSBFN_STAMPING_EXE="$<TARGET_FILE:aegsbfn-stamping>")
  add_dependencies(test_stamping_learning aegsbfn-stamping)
endif()
