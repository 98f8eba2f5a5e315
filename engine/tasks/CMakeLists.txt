add_library(tb_tasks STATIC
  placeholder.cc
)
target_link_libraries(tb_tasks PUBLIC tb_scene tb_recording tb_motion)
