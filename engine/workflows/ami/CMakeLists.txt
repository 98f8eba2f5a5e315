# The AMI workflow, adaptive motion imitation (Taghavi et al., n.d.; Multi-Joint AMI, n.d.): recordings, generated
# people, factor estimation, the DTW quality figure, instructor mode, the
# Mamdani fuzzy engine of Multi-Joint AMI, n.d., the DDPG learner of Taghavi et al., n.d., (tb_learning),
# skeleton retargeting, and the replay Task with the R_m rule (tb_runner);
# Multi-Joint AMI, n.d.: the generated fist bump, the GRU reference generator and the
# multi-joint loop Task.
add_library(tb_ami STATIC
  adaptation.cc
  ami_cli.cc
  ami_gru_cli.cc
  arm_retarget.cc
  ddpg_estimator.cc
  estimator.cc
  fist_bump.cc
  fuzzy.cc
  gru_generator.cc
  instructor.cc
  joint_recording.cc
  multijoint.cc
  multijoint_task.cc
  people.cc
  task.cc
)
target_link_libraries(tb_ami PUBLIC tb_runner tb_motion tb_learning tb_skeleton tb_scene tb_model tb_core)
target_link_libraries(tb_ami PRIVATE nlohmann_json::nlohmann_json)
