# tests for engine/learning (skipped with a message when built with TB_WITH_TORCH=OFF)
tb_add_test_executable(tb_learning_tests
  async_update_test.cc
  backend_test.cc
  ddpg_test.cc
  gaussian_policy_test.cc
  gru_regressor_test.cc
  mlp_test.cc
  model_files_test.cc
  named_tensor_test.cc
  ppo_test.cc
  python_interop_test.cc
  vae_test.cc
)
target_link_libraries(tb_learning_tests PRIVATE tb_learning)

# TB_PYTHON3_TORCH: found once in tests/CMakeLists.txt
target_compile_definitions(tb_learning_tests PRIVATE TB_PYTHON3_TORCH="${TB_PYTHON3_TORCH}")
