configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
add_library(tb_core STATIC
  atomic_file.cc
  csv.cc
  error.cc
  json_reader.cc
  mesh.cc
  ${CMAKE_CURRENT_BINARY_DIR}/version.cc
)
target_include_directories(tb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
