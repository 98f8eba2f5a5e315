# Scripted headless replays: the simulation recorder, replay scripts with a
# registry of driver types, the headless runner and the worker-process pool.
add_library(tb_replay STATIC
  joint_trajectory_driver.cc
  replay_runner.cc
  script.cc
  sim_recorder.cc
  worker_pool.cc
)
target_link_libraries(tb_replay
  PUBLIC tb_scene tb_recording tb_motion
  PRIVATE nlohmann_json::nlohmann_json)
