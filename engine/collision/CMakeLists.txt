# Distance and closest-point queries (FCL behind our own Shape type).
find_package(PkgConfig REQUIRED)
pkg_check_modules(TB_FCL REQUIRED fcl)

add_library(tb_collision STATIC
  distance.cc
)
target_link_libraries(tb_collision PUBLIC tb_core)
# Not the IMPORTED_TARGET: fcl.pc carries -std=c++11, which would override C++17.
target_include_directories(tb_collision SYSTEM PRIVATE ${TB_FCL_INCLUDE_DIRS})
target_link_libraries(tb_collision PRIVATE ${TB_FCL_LINK_LIBRARIES})
