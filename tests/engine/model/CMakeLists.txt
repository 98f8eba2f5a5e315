# tests for engine/model
tb_add_test_executable(tb_model_test
  package_path_test.cc
  urdf_loader_test.cc
  mesh_loader_test.cc
  kinematics_test.cc
  inspect_test.cc
  pose_library_test.cc
)
target_link_libraries(tb_model_test PRIVATE tb_model nlohmann_json::nlohmann_json)
