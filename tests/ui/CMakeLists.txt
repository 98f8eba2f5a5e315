tb_add_test_executable(tb_ui_tests
  golden_image_test.cc
  workbench_test.cc
)
target_link_libraries(tb_ui_tests PRIVATE tb_ui)
target_compile_definitions(tb_ui_tests PRIVATE TB_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
