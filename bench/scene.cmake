add_executable(tb_scene_bench ${CMAKE_CURRENT_LIST_DIR}/scene_bench.cc)
target_link_libraries(tb_scene_bench PRIVATE tb_scene benchmark::benchmark_main)
target_compile_definitions(tb_scene_bench PRIVATE TB_ASSETS_DIR="${TB_ASSETS_DIR}")
