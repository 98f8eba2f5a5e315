# The UI: renderer, platform layer (GLFW window, EGL headless) and panels.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TB_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(TB_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(TB_OPENGL REQUIRED IMPORTED_TARGET opengl)
pkg_check_modules(TB_STB REQUIRED IMPORTED_TARGET stb)
find_library(TB_IMGUI_LIB imgui REQUIRED)
find_path(TB_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)

add_library(tb_ui STATIC
  egl_context.cc
  glfw_window.cc
  gui_settings.cc
  headless.cc
  image.cc
  panels/ami_multijoint_section.cc
  panels/ami_panel.cc
  panels/dmp_panel.cc
  panels/teach_panel.cc
  panels/panels.cc
  panels/recording_panel.cc
  panels/task_run.cc
  panels/robot_panel.cc
  renderer.cc
  video_writer.cc
  widgets/brush.cc
  widgets/gizmo.cc
  widgets/layout_check.cc
  widgets/plot.cc
  widgets/ui_rect.cc
  workbench.cc
)
target_include_directories(tb_ui PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${TB_IMGUI_INCLUDE})
target_link_libraries(tb_ui
  PUBLIC tb_engine
  PRIVATE ${TB_IMGUI_LIB} PkgConfig::TB_STB PkgConfig::TB_GLFW PkgConfig::TB_EGL PkgConfig::TB_OPENGL PkgConfig::TB_STB
          nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# ImGui headers for panel code elsewhere in ui/ and for UI tests
add_library(tb_imgui INTERFACE)
target_include_directories(tb_imgui INTERFACE ${TB_IMGUI_INCLUDE})
target_link_libraries(tb_imgui INTERFACE ${TB_IMGUI_LIB} PkgConfig::TB_STB)
