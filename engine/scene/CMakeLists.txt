add_library(tb_scene STATIC
  placeholder.cc
)
target_link_libraries(tb_scene PUBLIC tb_core)
