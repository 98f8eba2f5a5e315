# tests for engine/runner
tb_add_test_executable(tb_runner_tests
  job_test.cc
  joint_trajectory_driver_test.cc
  run_claim_test.cc
  runner_test.cc
  script_test.cc
  sim_recorder_test.cc
  slurm_test.cc
  sweep_summary_test.cc
  task_session_test.cc
)
target_link_libraries(tb_runner_tests PRIVATE tb_runner)

# a second process for the run-claim tests: holds a claim, pauses inside one, runs a replay
add_executable(tb_run_claim_helper run_claim_helper.cc)
target_include_directories(tb_run_claim_helper PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_run_claim_helper PRIVATE tb_runner)
add_dependencies(tb_runner_tests tb_run_claim_helper)
target_compile_definitions(tb_runner_tests PRIVATE TB_RUN_CLAIM_HELPER="$<TARGET_FILE:tb_run_claim_helper>")

# the CLI through the real executable (needs the UI build)
if(TARGET teachbench)
  tb_add_test_executable(tb_runner_cli_tests replay_cli_test.cc replay_slurm_test.cc)
  target_link_libraries(tb_runner_cli_tests PRIVATE tb_runner)
  add_dependencies(tb_runner_cli_tests teachbench tb_run_claim_helper)
  target_compile_definitions(tb_runner_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>"
    TB_RUN_CLAIM_HELPER="$<TARGET_FILE:tb_run_claim_helper>")
endif()
