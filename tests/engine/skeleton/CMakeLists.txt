# tests for engine/skeleton
tb_add_test_executable(tb_skeleton_tests
  calibration_test.cc
  generator_test.cc
  nao_arm_test.cc
  ntu_skeleton_test.cc
  skeleton_draw_test.cc
)
target_link_libraries(tb_skeleton_tests PRIVATE tb_skeleton)

# `teachbench skeleton ...` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_skeleton_cli_tests skeleton_cli_test.cc)
  add_dependencies(tb_skeleton_cli_tests teachbench)
  target_compile_definitions(tb_skeleton_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_skeleton_cli_tests PRIVATE tb_core nlohmann_json::nlohmann_json)
endif()
