# Robot models: URDF loading (urdfdom), package:// resolution, meshes (our
# STL/OBJ/Collada readers; other formats through the assimp module),
# kinematics (FK, Jacobian, IK) and the `inspect` JSON. Third-party libraries
# are private: our headers expose only Eigen and tb types.
find_package(PkgConfig REQUIRED)
# urdfdom parses URDFs with TinyXML 2.6 (its parser header includes tinyxml.h;
# libtinyxml-dev is a dependency of liburdfdom-dev), so the URDF loader
# pre-validates with the same parser, for line numbers. The Collada reader is
# on tinyxml2 (libtinyxml2-dev), the maintained successor.
pkg_check_modules(TB_URDFDOM REQUIRED IMPORTED_TARGET urdfdom console_bridge tinyxml)
pkg_check_modules(TB_TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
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
  PRIVATE PkgConfig::TB_URDFDOM PkgConfig::TB_TINYXML2 nlohmann_json::nlohmann_json)

# assimp (and draco, minizip, ...) only in the module that mesh_loader.cc
# loads on the first mesh in another format than STL, OBJ or Collada.
add_library(tb_model_assimp MODULE assimp_module.cc)
target_include_directories(tb_model_assimp PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_model_assimp PRIVATE Eigen3::Eigen PkgConfig::TB_ASSIMP)
set_target_properties(tb_model_assimp PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(tb_model PRIVATE TB_MODEL_ASSIMP_MODULE="$<TARGET_FILE:tb_model_assimp>")
# Whatever links tb_model gets the module built too.
add_dependencies(tb_model tb_model_assimp)
