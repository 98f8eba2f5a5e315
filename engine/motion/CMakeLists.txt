add_library(tb_motion STATIC
  placeholder.cc
)
target_link_libraries(tb_motion PUBLIC tb_core)
