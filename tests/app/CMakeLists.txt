tb_add_test_executable(tb_cli_tests
  cli_test.cc
)
add_dependencies(tb_cli_tests teachbench)
target_compile_definitions(tb_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
target_link_libraries(tb_cli_tests PRIVATE tb_ui)
