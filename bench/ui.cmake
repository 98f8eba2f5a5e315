add_executable(tb_ui_bench ${CMAKE_CURRENT_LIST_DIR}/ui_bench.cc)
target_link_libraries(tb_ui_bench PRIVATE tb_ui benchmark::benchmark_main)
target_compile_definitions(tb_ui_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
