tb_add_test_executable(tb_collision_tests
  distance_test.cc
)
target_link_libraries(tb_collision_tests PRIVATE tb_collision)
