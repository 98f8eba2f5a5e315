# engine/learning: PPO updates, VAE and DDPG steps, GRU generation. Ratios against
# a plain Eigen forward pass of the same 2x64 MLP in the same run.
add_executable(tb_learning_bench ${CMAKE_CURRENT_LIST_DIR}/learning_bench.cc)
target_link_libraries(tb_learning_bench PRIVATE tb_learning benchmark::benchmark_main)
