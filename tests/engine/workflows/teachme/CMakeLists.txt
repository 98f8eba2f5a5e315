# tests for engine/workflows/teachme
tb_add_test_executable(tb_teachme_tests
  evaluation_test.cc
  models_test.cc
  phases_test.cc
  python_interop_test.cc
  reference_motions_test.cc
  rewards_test.cc
  task_test.cc
  taught_frames_test.cc
  teaching_test.cc
)
target_link_libraries(tb_teachme_tests PRIVATE tb_teachme tb_workflows tb_test_alloc nlohmann_json::nlohmann_json)

# TB_PYTHON3_TORCH: found once in tests/CMakeLists.txt
target_compile_definitions(tb_teachme_tests PRIVATE TB_PYTHON3_TORCH="${TB_PYTHON3_TORCH}")

# `teachbench teachme ...` through the real executable (built with the UI)
if(TARGET teachbench)
  tb_add_test_executable(tb_teachme_cli_tests teachme_cli_test.cc teachme_phases_cli_test.cc teachme_replay_cli_test.cc)
  add_dependencies(tb_teachme_cli_tests teachbench)
  target_compile_definitions(tb_teachme_cli_tests PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
  target_link_libraries(tb_teachme_cli_tests PRIVATE tb_core tb_teachme nlohmann_json::nlohmann_json)
endif()

# teaching sessions: the journal, resume, replay and the SIGKILL tests (a child
# process that teaches until it is killed)
add_executable(tb_teach_session_child session_child.cc)
target_include_directories(tb_teach_session_child PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_teach_session_child PRIVATE tb_teachme)
tb_add_test_executable(tb_teachme_session_tests journal_test.cc session_test.cc)
add_dependencies(tb_teachme_session_tests tb_teach_session_child)
target_compile_definitions(tb_teachme_session_tests PRIVATE TB_SESSION_CHILD_EXE="$<TARGET_FILE:tb_teach_session_child>")
target_link_libraries(tb_teachme_session_tests PRIVATE tb_teachme nlohmann_json::nlohmann_json)
