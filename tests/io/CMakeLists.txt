aegsbfn_add_test(test_io
  SOURCES test_byte_codec.cpp test_network_checkpoint.cpp test_atomic_write.cpp
          test_monitor.cpp test_golden_checkpoint.cpp test_agent_checkpoint.cpp
          test_monitor_torn.cpp
  LABELS unit io)

# Writes the golden files of the current format (run by hand, once per format version).
add_executable(make_golden_checkpoints make_golden_checkpoints.cpp)
target_link_libraries(make_golden_checkpoints PRIVATE aegsbfn::aegsbfn aegsbfn_warnings)
target_include_directories(make_golden_checkpoints PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
