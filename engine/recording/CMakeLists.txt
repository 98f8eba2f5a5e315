add_library(tb_recording STATIC
  placeholder.cc
)
target_link_libraries(tb_recording PUBLIC tb_core)
