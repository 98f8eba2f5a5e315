# tests for engine/model
tb_add_test_executable(tb_model_test
  package_path_test.cc
  urdf_loader_test.cc
  mesh_loader_test.cc
  mesh_readers_test.cc
  kinematics_test.cc
  inspect_test.cc
  pose_library_test.cc
)
# mesh_readers_test compares our STL, OBJ and Collada readers with assimp's on well-formed files
find_package(PkgConfig REQUIRED)
pkg_check_modules(TB_TEST_ASSIMP REQUIRED IMPORTED_TARGET assimp)
target_link_libraries(tb_model_test PRIVATE tb_model tb_test_alloc nlohmann_json::nlohmann_json PkgConfig::TB_TEST_ASSIMP)
