# DMP learning and rollout (engine/motion). Ratios against the 1-D rollout baseline.
add_executable(tb_motion_bench ${CMAKE_CURRENT_LIST_DIR}/motion_bench.cc)
target_link_libraries(tb_motion_bench PRIVATE tb_motion benchmark::benchmark_main)
