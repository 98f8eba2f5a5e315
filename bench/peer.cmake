# teachbench against the MuJoCo peer benchmark (bench/peers/mujoco_bed) in one
# process. MuJoCo is optional and bench-only (Debian libmujoco-dev): without it,
# or with TB_WITH_MUJOCO_PEER=OFF, the bench is skipped with one STATUS line.
string(TOUPPER "${TB_WITH_MUJOCO_PEER}" tb_peer_mode)
if(NOT tb_peer_mode STREQUAL "AUTO" AND NOT TB_WITH_MUJOCO_PEER)
  message(STATUS "tb_peer_bench: skipped (TB_WITH_MUJOCO_PEER=${TB_WITH_MUJOCO_PEER})")
  return()
endif()
find_library(TB_MUJOCO_LIBRARY mujoco)
find_path(TB_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
if(NOT TB_MUJOCO_LIBRARY OR NOT TB_MUJOCO_INCLUDE_DIR)
  if(NOT tb_peer_mode STREQUAL "AUTO")
    message(FATAL_ERROR "TB_WITH_MUJOCO_PEER=${TB_WITH_MUJOCO_PEER} but libmujoco or <mujoco/mujoco.h> was not found (apt-get install libmujoco-dev)")
  endif()
  message(STATUS "tb_peer_bench: skipped (MuJoCo not found; apt-get install libmujoco-dev to build it)")
  return()
endif()
add_executable(tb_peer_bench ${CMAKE_CURRENT_LIST_DIR}/peer_bench.cc)
target_include_directories(tb_peer_bench SYSTEM PRIVATE ${TB_MUJOCO_INCLUDE_DIR})
target_link_libraries(tb_peer_bench PRIVATE tb_bed_bathing ${TB_MUJOCO_LIBRARY} benchmark::benchmark_main)
target_compile_definitions(tb_peer_bench PRIVATE
  TB_PEER_MUJOCO_BED_XML="${CMAKE_CURRENT_LIST_DIR}/peers/mujoco_bed/bed_bathing.xml")
