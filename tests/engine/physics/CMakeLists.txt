tb_add_test_executable(tb_physics_tests
  servoed_arm_test.cc
  joint_space_test.cc
  lcp_test.cc
  step_control_test.cc
  world_test.cc
)
target_link_libraries(tb_physics_tests PRIVATE tb_physics tb_test_alloc)

# The MuJoCo oracle (libmujoco-dev, optional and test-only, as the peer bench):
# without it the oracle tests skip with a message; CI installs it (scripts/setup.sh).
find_library(TB_MUJOCO_ORACLE_LIBRARY mujoco)
find_path(TB_MUJOCO_ORACLE_INCLUDE_DIR mujoco/mujoco.h)
tb_add_test_executable(tb_physics_oracle_tests mujoco_oracle_test.cc)
target_link_libraries(tb_physics_oracle_tests PRIVATE tb_physics)
if(TB_MUJOCO_ORACLE_LIBRARY AND TB_MUJOCO_ORACLE_INCLUDE_DIR)
  target_compile_definitions(tb_physics_oracle_tests PRIVATE TB_HAVE_MUJOCO)
  target_include_directories(tb_physics_oracle_tests SYSTEM PRIVATE ${TB_MUJOCO_ORACLE_INCLUDE_DIR})
  target_link_libraries(tb_physics_oracle_tests PRIVATE ${TB_MUJOCO_ORACLE_LIBRARY})
else()
  message(STATUS "tb_physics_oracle_tests: MuJoCo not found (apt-get install libmujoco-dev): the oracle tests will skip")
endif()
