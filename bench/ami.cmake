# Workflow C (engine/workflows/ami): the fast factor estimator. Ratio against a
# naive 2-D grid search in the same run.
add_executable(tb_ami_bench ${CMAKE_CURRENT_LIST_DIR}/ami_bench.cc)
target_link_libraries(tb_ami_bench PRIVATE tb_ami benchmark::benchmark_main)
