# The Teach tab (ui/panels/teach_panel): GUI frame time while a phase-3 update
# runs in the background against an idle frame, the time from Enter to the next
# frame being ready, and frames a scripted teacher confirms per minute through
# the real panel, as ratios against an idle frame measured in the same run.
add_executable(tb_teach_panel_bench ${CMAKE_CURRENT_LIST_DIR}/teach_panel_bench.cc)
target_link_libraries(tb_teach_panel_bench PRIVATE tb_ui benchmark::benchmark_main)
target_compile_definitions(tb_teach_panel_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
