# Workflow C, adaptive motion imitation (seeds 000 and 001): recordings, generated
# people, factor estimation, the DTW quality figure, instructor mode, the
# Mamdani fuzzy engine of seed 001.
add_library(tb_ami STATIC
  adaptation.cc
  ami_cli.cc
  estimator.cc
  fuzzy.cc
  instructor.cc
  joint_recording.cc
  people.cc
)
target_link_libraries(tb_ami PUBLIC tb_motion tb_core)
target_link_libraries(tb_ami PRIVATE nlohmann_json::nlohmann_json)
