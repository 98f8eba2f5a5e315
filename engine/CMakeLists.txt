# The engine: everything that simulates, learns and records. Links no GL,
# GLFW, EGL or ImGui, so it builds and tests on a machine with no display.
# One library per module; `tb_engine` is the umbrella the UI and app link.

add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(collision)
add_subdirectory(physics)
add_subdirectory(control)
add_subdirectory(motion)
add_subdirectory(learning)
add_subdirectory(recording)
add_subdirectory(scene)
add_subdirectory(skeleton)
add_subdirectory(runner)
add_subdirectory(workflows)

add_library(tb_engine INTERFACE)
target_link_libraries(tb_engine INTERFACE
  tb_core tb_model tb_collision tb_physics tb_control tb_motion tb_learning tb_recording tb_scene tb_skeleton
  tb_runner tb_workflows)
