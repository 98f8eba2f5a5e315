# Rigid-body simulation (ODE behind tb::World) and simulation pacing.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TB_ODE REQUIRED ode)

add_library(tb_physics STATIC
  servoed_arm.cc
  joint_space.cc
  mass_props.cc
  step_control.cc
  world.cc
)
target_link_libraries(tb_physics PUBLIC tb_core tb_model tb_collision)
target_include_directories(tb_physics SYSTEM PRIVATE ${TB_ODE_INCLUDE_DIRS})
target_compile_options(tb_physics PRIVATE ${TB_ODE_CFLAGS_OTHER})
target_link_libraries(tb_physics PRIVATE ${TB_ODE_LINK_LIBRARIES})
