add_library(tb_physics STATIC
  placeholder.cc
)
target_link_libraries(tb_physics PUBLIC tb_core)
