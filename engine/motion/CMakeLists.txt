add_library(tb_motion STATIC
  dmp.cc
  dmp_cli.cc
  dmp_io.cc
  dmp_pose.cc
  dtw.cc
  forcing_term.cc
  fourier.cc
  quaternion_dmp.cc
  sodtw.cc
  trajectory.cc
)
target_link_libraries(tb_motion PUBLIC tb_core)
target_link_libraries(tb_motion PRIVATE nlohmann_json::nlohmann_json)
