tb_add_test_executable(tb_scene_tests
  camera_test.cc
  draw_list_test.cc
  person_test.cc
  scene_test.cc
  simulation_test.cc
)
target_link_libraries(tb_scene_tests PRIVATE tb_scene)
