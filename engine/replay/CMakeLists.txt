add_library(tb_replay STATIC
  placeholder.cc
)
target_link_libraries(tb_replay PUBLIC tb_scene tb_recording tb_motion)
