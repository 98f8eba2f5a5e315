# tests for engine/workflows/bed_bathing
tb_add_test_executable(tb_bed_bathing_tests
  avoid_zones_test.cc
  task_test.cc
  reward_test.cc
  same_recording_test.cc
  session_test.cc
  executor_test.cc
  preview_test.cc
  wipe_demo_test.cc
  wiping_markers_test.cc
)
target_link_libraries(tb_bed_bathing_tests PRIVATE tb_bed_bathing nlohmann_json::nlohmann_json)

# `teachbench dmp run --json` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_bed_bathing_cli_tests dmp_run_cli_test.cc)
  add_dependencies(tb_bed_bathing_cli_tests teachbench)
  target_compile_definitions(tb_bed_bathing_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_bed_bathing_cli_tests PRIVATE nlohmann_json::nlohmann_json)
endif()
