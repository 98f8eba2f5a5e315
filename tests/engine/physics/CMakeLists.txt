tb_add_test_executable(tb_physics_tests
  servoed_arm_test.cc
  joint_space_test.cc
  step_control_test.cc
  world_test.cc
)
target_link_libraries(tb_physics_tests PRIVATE tb_physics tb_test_alloc)
