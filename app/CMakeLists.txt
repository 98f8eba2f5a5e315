find_package(CLI11 REQUIRED)
add_executable(teachbench
  cli.cc
  gui_main.cc
  main.cc
)
target_link_libraries(teachbench PRIVATE tb_ui tb_engine CLI11::CLI11)
