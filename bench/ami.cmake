# Workflow C (engine/workflows/ami): the fast factor estimator (ratio against a
# naive 2-D grid search in the same run) and the fuzzy inference.
add_executable(tb_ami_bench ${CMAKE_CURRENT_LIST_DIR}/ami_bench.cc)
target_link_libraries(tb_ami_bench PRIVATE tb_ami benchmark::benchmark_main)
target_compile_definitions(tb_ami_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
