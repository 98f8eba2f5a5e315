configure_file(version.cc.in ${CMAKE_CURRENT_BINARY_DIR}/version.cc @ONLY)
add_library(tb_core STATIC
  atomic_file.cc
  crc32.cc
  csv.cc
  error.cc
  json_reader.cc
  mesh.cc
  module_loader.cc
  zip_check.cc
  ${CMAKE_CURRENT_BINARY_DIR}/version.cc
)
target_include_directories(tb_core PUBLIC ${PROJECT_SOURCE_DIR})
# zlib: CRC-32 (crc32.cc), and the .pt check inflates the deflated entries of a TorchScript file (zip_check.cc)
find_package(ZLIB REQUIRED)
target_link_libraries(tb_core PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS} PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
# PIC: also linked into the learning module libtb_learning_torch.so (engine/learning).
set_target_properties(tb_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
