tb_add_test_executable(tb_recording_tests
  export_test.cc
  recording_test.cc
  recording_writer_test.cc
)
target_link_libraries(tb_recording_tests PRIVATE tb_recording tb_test_alloc nlohmann_json::nlohmann_json)
