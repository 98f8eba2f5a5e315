# Workflow C, adaptive motion imitation (seeds 000 and 001): recordings, generated
# people, factor estimation, the DTW quality figure, instructor mode, the
# Mamdani fuzzy engine of seed 001, the DDPG learner of seed 000 (tb_learning),
# skeleton retargeting, and the replay Task with the R_m rule (tb_runner);
# seed 001: the generated fist bump, the GRU reference generator and the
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
