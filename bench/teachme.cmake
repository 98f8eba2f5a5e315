# TeachMe's phases (engine/workflows/teachme): a phase-3 update, phase-2 frames
# per second and the whole 500k-frame pretrain, as ratios against a plain Eigen
# forward pass of the 2x64 actor measured in the same run.
add_executable(tb_teachme_bench ${CMAKE_CURRENT_LIST_DIR}/teachme_bench.cc)
target_link_libraries(tb_teachme_bench PRIVATE tb_teachme benchmark::benchmark_main)
