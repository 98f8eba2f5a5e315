# Bed-bathing execution (engine/tasks) and the DMP panel's live re-rollout (ui).
# Figures are ratios: compliance on vs off, slider drag vs idle frame.
add_executable(tb_tasks_bench ${CMAKE_CURRENT_LIST_DIR}/tasks_bench.cc)
target_link_libraries(tb_tasks_bench PRIVATE tb_tasks benchmark::benchmark_main)
target_compile_definitions(tb_tasks_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
if(TARGET tb_ui)
  target_link_libraries(tb_tasks_bench PRIVATE tb_ui)
  target_compile_definitions(tb_tasks_bench PRIVATE TB_TASKS_BENCH_UI=1)
endif()
