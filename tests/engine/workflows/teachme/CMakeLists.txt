# tests for engine/workflows/teachme
tb_add_test_executable(tb_teachme_tests
  rewards_test.cc
)
target_link_libraries(tb_teachme_tests PRIVATE tb_teachme)

# `teachbench teachme score` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_teachme_cli_tests teachme_cli_test.cc)
  add_dependencies(tb_teachme_cli_tests teachbench)
  target_compile_definitions(tb_teachme_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_teachme_cli_tests PRIVATE tb_core nlohmann_json::nlohmann_json)
endif()
