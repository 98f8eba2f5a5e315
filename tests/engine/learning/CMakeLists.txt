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

# A python3 that imports torch (Debian's python3-torch: /usr/bin/python3, which a
# pyenv python3 on PATH may hide) for the interop tests; without one they skip.
if(NOT TB_PYTHON3_TORCH)
  foreach(py /usr/bin/python3 python3)
    execute_process(COMMAND ${py} -c "import torch" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(TB_PYTHON3_TORCH ${py} CACHE STRING "python3 with torch for the learning interop tests" FORCE)
      break()
    endif()
  endforeach()
endif()
target_compile_definitions(tb_learning_tests PRIVATE TB_PYTHON3_TORCH="${TB_PYTHON3_TORCH}")
