# The AMI workflow (engine/workflows/ami): the fast factor estimator (ratio against a
# naive 2-D grid search in the same run), one DDPG episode (ratio against the
# fast estimator) and the fuzzy inference; Multi-Joint AMI, n.d.: the GRU generator's 180
# samples and a training epoch (ratio against sampling the Fourier reference),
# the multi-joint SODTW of a recording and the GRU input vector.
add_executable(tb_ami_bench ${CMAKE_CURRENT_LIST_DIR}/ami_bench.cc)
target_link_libraries(tb_ami_bench PRIVATE tb_ami benchmark::benchmark_main)
target_compile_definitions(tb_ami_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
