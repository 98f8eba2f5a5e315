# tests for engine/tasks
tb_add_test_executable(tb_tasks_tests
  avoid_zones_test.cc
  bed_bathing_driver_test.cc
  bed_bathing_reward_test.cc
  bed_bathing_session_test.cc
  bed_bathing_test.cc
  wipe_demo_test.cc
  wiping_markers_test.cc
)
target_link_libraries(tb_tasks_tests PRIVATE tb_tasks nlohmann_json::nlohmann_json)

# `teachbench dmp run --json` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_tasks_cli_tests dmp_run_cli_test.cc)
  add_dependencies(tb_tasks_cli_tests teachbench)
  target_compile_definitions(tb_tasks_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_tasks_cli_tests PRIVATE nlohmann_json::nlohmann_json)
endif()
