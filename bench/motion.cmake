# DMP learning and rollout (engine/motion). Ratios against the 1-D rollout baseline.
add_executable(tb_motion_bench ${CMAKE_CURRENT_LIST_DIR}/motion_bench.cc)
target_link_libraries(tb_motion_bench PRIVATE tb_motion benchmark::benchmark_main)
# Periodic motions (Fourier, DTW, SODTW). Ratios against a naive full-matrix DTW.
add_executable(tb_motion_series_bench ${CMAKE_CURRENT_LIST_DIR}/motion_series_bench.cc)
target_link_libraries(tb_motion_series_bench PRIVATE tb_motion benchmark::benchmark_main)
