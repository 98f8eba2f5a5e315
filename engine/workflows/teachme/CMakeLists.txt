# Workflow A (TeachMe, seed 002): rewards L_p2 and L_p3.
add_library(tb_teachme STATIC
  rewards.cc
)
target_link_libraries(tb_teachme PUBLIC tb_skeleton)
