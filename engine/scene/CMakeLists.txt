add_library(tb_scene STATIC
  camera.cc
  draw_list.cc
  person.cc
  scene.cc
  scene_runtime.cc
  sim_report.cc
  simulation.cc
)
target_link_libraries(tb_scene PUBLIC tb_core tb_model tb_physics PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(tb_scene PRIVATE TB_DEFAULT_ASSETS_DIR="${TB_ASSETS_DIR}")
