# Runs workflow tasks on a simulation: the Task interface, the one runner
# (interactive sessions and headless runs into a run folder), the simulation
# recorder, replay scripts with a registry of task types, the worker-process
# pool for sweeps, Slurm array scripts and sweep summaries, background jobs.
add_library(tb_runner STATIC
  job.cc
  joint_trajectory_driver.cc
  link_path_recorder.cc
  replay_sweep.cc
  run_claim.cc
  runner.cc
  script.cc
  sim_recorder.cc
  slurm.cc
  sweep_summary.cc
  worker_pool.cc
)
target_link_libraries(tb_runner
  PUBLIC tb_scene tb_recording tb_motion
  PRIVATE nlohmann_json::nlohmann_json)
