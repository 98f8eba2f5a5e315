# The TeachMe workflow (TeachMe, n.d.): rewards L_p2 and L_p3, the NAO reference
# motions, skeleton frame sets, the three networks and their model folder, the
# three learning phases, the evaluation, the teaching session with the scripted
# teacher, its Task and the command-line work.
add_library(tb_teachme STATIC
  datasets.cc
  evaluation.cc
  journal.cc
  models.cc
  phases.cc
  reference_motions.cc
  rewards.cc
  session.cc
  task.cc
  taught_frames.cc
  teachme_cli.cc
  teaching.cc
)
target_link_libraries(tb_teachme PUBLIC tb_skeleton tb_learning tb_runner PRIVATE nlohmann_json::nlohmann_json)
