# The bed-bathing workflow: DMP editing with compliance and avoid zones on the bed-bathing
# scene (RL for Robotic Assisted Tasks, n.d.). Plan, executor (with compliance, avoid zones,
# markers, reward, metrics), report formatting, sessions and the Task.
add_library(tb_bed_bathing STATIC
  avoid_zones.cc
  compliance.cc
  executor.cc
  metrics.cc
  physics.cc
  plan.cc
  proximity.cc
  report.cc
  reward.cc
  session.cc
  task.cc
  wipe_demo.cc
  wiping_markers.cc
)
target_link_libraries(tb_bed_bathing PUBLIC tb_scene tb_recording tb_motion tb_collision tb_model tb_control tb_runner)
target_link_libraries(tb_bed_bathing PRIVATE nlohmann_json::nlohmann_json)
