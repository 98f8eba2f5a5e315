# Replay benchmarks: recording overhead on bed_bathing (steps/s with and
# without recording every stream), export throughput, and the parallel
# speed-up of a 4-point sweep with 1 vs 2 worker processes.
add_executable(tb_runner_bench ${CMAKE_CURRENT_LIST_DIR}/runner_bench.cc)
target_link_libraries(tb_runner_bench PRIVATE tb_runner benchmark::benchmark_main)
target_compile_definitions(tb_runner_bench PRIVATE TB_ASSETS_DIR_BENCH="${PROJECT_SOURCE_DIR}/assets")
if(TARGET teachbench)
  add_dependencies(tb_runner_bench teachbench)
  target_compile_definitions(tb_runner_bench PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")
endif()
