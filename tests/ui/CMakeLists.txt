tb_add_test_executable(tb_ui_tests
  golden_image_test.cc
  workbench_test.cc
  robot_drag_test.cc
)
target_link_libraries(tb_ui_tests PRIVATE tb_ui tb_imgui)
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

# the clipped-text check and the first hour (a newcomer's path through every tab)
tb_add_test_executable(tb_layout_ui_tests layout_check_test.cc)
target_link_libraries(tb_layout_ui_tests PRIVATE tb_ui tb_imgui)
tb_add_test_executable(tb_first_hour_ui_tests first_hour_test.cc)
target_link_libraries(tb_first_hour_ui_tests PRIVATE tb_ui)
