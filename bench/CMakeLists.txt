# Google Benchmark programs, one per module (bench/<module>.cmake adds them).
# Figures go in the issue notes as ratios against a baseline in the same run.
foreach(m core model collision physics motion learning recording scene skeleton teachme runner bed_bathing ami ui teach_panel app peer python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${m}.cmake)
  endif()
endforeach()
