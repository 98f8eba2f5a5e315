# Motion control shared by every workflow: time-scaling profiles, joint-space
# moves and the Cartesian tracker (IK seeded from the last solution plus a
# velocity feed-forward for the PD servo).
add_library(tb_control STATIC
  cartesian_tracker.cc
  joint_move.cc
)
target_link_libraries(tb_control PUBLIC tb_model)
