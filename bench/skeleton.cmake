# Skeleton benchmarks (engine/skeleton, engine/workflows/teachme): NTU reader
# throughput against a bare strtod pass over the same text, L_p2 evaluations
# against one NAO forward kinematics, calibration and generation per frame.
add_executable(tb_skeleton_bench ${CMAKE_CURRENT_LIST_DIR}/skeleton_bench.cc)
target_link_libraries(tb_skeleton_bench PRIVATE tb_skeleton tb_teachme benchmark::benchmark_main)
target_compile_definitions(tb_skeleton_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
