# Bed-bathing execution (engine/workflows/bed_bathing) and the DMP panel's live re-rollout (ui).
# Figures are ratios: compliance on vs off, slider drag vs idle frame.
add_executable(tb_bed_bathing_bench ${CMAKE_CURRENT_LIST_DIR}/bed_bathing_bench.cc)
target_link_libraries(tb_bed_bathing_bench PRIVATE tb_bed_bathing benchmark::benchmark_main)
target_compile_definitions(tb_bed_bathing_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
if(TARGET tb_ui)
  target_link_libraries(tb_bed_bathing_bench PRIVATE tb_ui)
  target_compile_definitions(tb_bed_bathing_bench PRIVATE TB_BED_BATHING_BENCH_UI=1)
endif()
