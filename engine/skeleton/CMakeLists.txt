# Skeletons for the TeachMe workflow (TeachMe, n.d.): NTU RGB+D `.skeleton` files, the main
# body and corrupted-frame filter, calibration into the NAO frame, the NAO
# arm points by FK, a generator of NTU-format clips with teacher poses, and
# the skeleton's draw lines.
add_library(tb_skeleton STATIC
  calibration.cc
  generator.cc
  nao_arm.cc
  ntu_skeleton.cc
  skeleton_draw.cc
)
target_link_libraries(tb_skeleton PUBLIC tb_core tb_model tb_scene PRIVATE nlohmann_json::nlohmann_json)
