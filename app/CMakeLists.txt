find_package(CLI11 REQUIRED)
add_executable(teachbench
  cli.cc
  cmd_ami.cc
  cmd_dmp.cc
  cmd_export.cc
  cmd_render.cc
  cmd_replay.cc
  cmd_sim.cc
  cmd_skeleton.cc
  cmd_teachme.cc
  gui_main.cc
  main.cc
  replay_slurm.cc
)
target_link_libraries(teachbench PRIVATE tb_ui tb_engine CLI11::CLI11)
