# tests for engine/runner
tb_add_test_executable(tb_runner_tests
  job_test.cc
  joint_trajectory_driver_test.cc
  runner_test.cc
  script_test.cc
  sim_recorder_test.cc
  slurm_test.cc
  sweep_summary_test.cc
  task_session_test.cc
)
target_link_libraries(tb_runner_tests PRIVATE tb_runner)

# the CLI through the real executable (needs the UI build)
if(TARGET teachbench)
  tb_add_test_executable(tb_runner_cli_tests replay_cli_test.cc replay_slurm_test.cc)
  target_link_libraries(tb_runner_cli_tests PRIVATE tb_runner)
  add_dependencies(tb_runner_cli_tests teachbench)
  target_compile_definitions(tb_runner_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
endif()
