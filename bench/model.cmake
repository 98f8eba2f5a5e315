# Kinematics benchmarks: FK, Jacobian and IK of the 7-DOF Sawyer-type arm,
# against FK of a 1-DOF chain as the baseline for ratios.
add_executable(tb_model_bench ${CMAKE_CURRENT_LIST_DIR}/model_bench.cc)
target_link_libraries(tb_model_bench PRIVATE tb_model benchmark::benchmark_main)
target_compile_definitions(tb_model_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
