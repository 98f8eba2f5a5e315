# Task execution: the bed-bathing wipe (workflow B) on top of the DMP engine,
# the scene simulation, FCL distances and recordings; its replay driver.
add_library(tb_bed_bathing STATIC
  avoid_zones.cc
  executor.cc
  task.cc
  session.cc
  reward.cc
  wipe_demo.cc
  wiping_markers.cc
)
target_link_libraries(tb_bed_bathing PUBLIC tb_scene tb_recording tb_motion tb_collision tb_model tb_runner)
target_link_libraries(tb_bed_bathing PRIVATE nlohmann_json::nlohmann_json)
