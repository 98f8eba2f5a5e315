add_library(tb_collision STATIC
  placeholder.cc
)
target_link_libraries(tb_collision PUBLIC tb_core)
