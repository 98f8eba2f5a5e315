# Physics and collision benchmarks: ODE steps/s with and without contacts,
# FCL distance query time.
add_executable(tb_physics_bench ${CMAKE_CURRENT_LIST_DIR}/physics_bench.cc)
target_link_libraries(tb_physics_bench PRIVATE tb_physics tb_collision benchmark::benchmark_main)
