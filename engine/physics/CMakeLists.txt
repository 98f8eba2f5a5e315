# Rigid-body simulation (ODE behind tb::World) and simulation pacing.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TB_ODE REQUIRED ode)

add_library(tb_physics STATIC
  servoed_arm.cc
  joint_space.cc
  joint_space_rows.cc
  lcp.cc
  mass_props.cc
  multibody.cc
  step_control.cc
  world.cc
)
target_link_libraries(tb_physics PUBLIC tb_core tb_model tb_collision)
target_include_directories(tb_physics SYSTEM PRIVATE ${TB_ODE_INCLUDE_DIRS})
target_compile_options(tb_physics PRIVATE ${TB_ODE_CFLAGS_OTHER})
target_link_libraries(tb_physics PRIVATE ${TB_ODE_LINK_LIBRARIES})

# The Dantzig LCP that dWorldStep uses, packaged standalone by DART
# (libdart-external-odelcpsolver-dev): the contact solver's exact fallback and
# WorldOptions::contact_solver kDantzig. Without it the Gauss-Seidel solve
# runs alone and reports what it did not converge.
find_path(TB_ODELCP_INCLUDE_DIR dart/external/odelcpsolver/lcp.h)
find_library(TB_ODELCP_LIBRARY dart-external-odelcpsolver)
if(TB_ODELCP_INCLUDE_DIR AND TB_ODELCP_LIBRARY)
  message(STATUS "physics: Dantzig LCP (${TB_ODELCP_LIBRARY})")
  set_source_files_properties(lcp.cc PROPERTIES COMPILE_DEFINITIONS TB_HAVE_ODELCP)
  target_include_directories(tb_physics SYSTEM PRIVATE ${TB_ODELCP_INCLUDE_DIR})
  target_link_libraries(tb_physics PRIVATE ${TB_ODELCP_LIBRARY})
else()
  message(STATUS "physics: no Dantzig LCP (libdart-external-odelcpsolver-dev): Gauss-Seidel alone")
endif()
