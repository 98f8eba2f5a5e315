add_library(tb_model STATIC
  robot_model.cc
)
target_link_libraries(tb_model PUBLIC tb_core)
