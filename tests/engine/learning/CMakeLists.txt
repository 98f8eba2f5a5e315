# tests for engine/learning (skipped with a message when built with TB_WITH_TORCH=OFF)
tb_add_test_executable(tb_learning_tests
  gaussian_policy_test.cc
  mlp_test.cc
  named_tensor_test.cc
  ppo_test.cc
  vae_test.cc
)
target_link_libraries(tb_learning_tests PRIVATE tb_learning)
