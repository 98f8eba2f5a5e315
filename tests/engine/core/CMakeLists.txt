tb_add_test_executable(tb_core_tests
  atomic_file_test.cc
  crc32_test.cc
  csv_test.cc
  error_test.cc
  json_reader_test.cc
  mesh_test.cc
  zip_check_test.cc
)
target_link_libraries(tb_core_tests PRIVATE tb_core)
