# tests for engine/workflows/ami
tb_add_test_executable(tb_ami_tests
  adaptation_test.cc
  arm_retarget_test.cc
  estimator_test.cc
  fist_bump_test.cc
  fuzzy_test.cc
  instructor_test.cc
  joint_recording_test.cc
  multijoint_test.cc
  people_test.cc
  task_test.cc
)
target_link_libraries(tb_ami_tests PRIVATE tb_ami nlohmann_json::nlohmann_json)
target_include_directories(tb_ami_tests PRIVATE ${PROJECT_SOURCE_DIR})

# the GRU generator trains for a few seconds per test
tb_add_test_executable(tb_ami_gru_tests gru_generator_test.cc multijoint_task_test.cc multijoint_script_test.cc)
target_link_libraries(tb_ami_gru_tests PRIVATE tb_ami nlohmann_json::nlohmann_json)
target_include_directories(tb_ami_gru_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tb_ami_gru_tests PRIVATE TB_PYTHON3_TORCH="${TB_PYTHON3_TORCH}")

# DDPG trains for a few seconds per test, and registers "ddpg" (its own process)
tb_add_test_executable(tb_ami_ddpg_tests ddpg_estimator_test.cc)
target_link_libraries(tb_ami_ddpg_tests PRIVATE tb_ami)
target_include_directories(tb_ami_ddpg_tests PRIVATE ${PROJECT_SOURCE_DIR})

# `teachbench ami ...` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_ami_cli_tests ami_cli_test.cc)
  add_dependencies(tb_ami_cli_tests teachbench)
  target_compile_definitions(tb_ami_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_ami_cli_tests PRIVATE nlohmann_json::nlohmann_json)
  target_include_directories(tb_ami_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
