# Robot models: URDF loading (urdfdom), package:// resolution, meshes
# (assimp), kinematics (FK, Jacobian, IK) and the `inspect` JSON. Third-party
# libraries are private: our headers expose only Eigen and tb types.
find_package(PkgConfig REQUIRED)
# urdfdom's parser header includes tinyxml.h (libtinyxml-dev is a dependency
# of liburdfdom-dev), and we use TinyXML to pre-validate URDFs with line numbers.
pkg_check_modules(TB_URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge tinyxml)
pkg_check_modules(TB_ASSIMP REQUIRED IMPORTED_TARGET assimp)

add_library(tb_model STATIC
  robot_model.cc
  package_path.cc
  urdf_loader.cc
  mesh_loader.cc
  collada.cc
  stl_obj.cc
  xml_check.cc
  kinematics.cc
  inspect.cc
  pose_library.cc
)
target_link_libraries(tb_model
  PUBLIC tb_core Eigen3::Eigen
  PRIVATE PkgConfig::TB_URDFDOM PkgConfig::TB_ASSIMP nlohmann_json::nlohmann_json)
