# Task execution: the bed-bathing wipe (workflow B) on top of the DMP engine,
# the scene simulation, FCL distances and recordings; its replay driver.
add_library(tb_tasks STATIC
  avoid_zones.cc
  bed_bathing.cc
  bed_bathing_driver.cc
  bed_bathing_session.cc
  bed_bathing_reward.cc
  wipe_demo.cc
  wiping_markers.cc
)
target_link_libraries(tb_tasks PUBLIC tb_scene tb_recording tb_motion tb_collision tb_model tb_replay)
target_link_libraries(tb_tasks PRIVATE nlohmann_json::nlohmann_json)
