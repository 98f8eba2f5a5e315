tb_add_test_executable(tb_ui_tests
  golden_image_test.cc
  workbench_test.cc
  robot_drag_test.cc
)
target_link_libraries(tb_ui_tests PRIVATE tb_ui)
target_compile_definitions(tb_ui_tests PRIVATE TB_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

# workflow panels driven headless (each its own executable)
tb_add_test_executable(tb_recording_ui_tests recording_panel_test.cc)
target_link_libraries(tb_recording_ui_tests PRIVATE tb_ui)
tb_add_test_executable(tb_dmp_ui_tests dmp_panel_test.cc)
target_link_libraries(tb_dmp_ui_tests PRIVATE tb_ui)
tb_add_test_executable(tb_ami_ui_tests ami_panel_test.cc)
target_link_libraries(tb_ami_ui_tests PRIVATE tb_ui nlohmann_json::nlohmann_json)
tb_add_test_executable(tb_teach_ui_tests teach_panel_test.cc)
target_link_libraries(tb_teach_ui_tests PRIVATE tb_ui)
