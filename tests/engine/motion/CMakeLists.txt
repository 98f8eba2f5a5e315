# tests for engine/motion (DMP part)
tb_add_test_executable(tb_motion_dmp_tests
  dmp_alloc_test.cc
  dmp_cli_test.cc
  dmp_io_test.cc
  dmp_pose_test.cc
  dmp_test.cc
  forcing_term_test.cc
  quaternion_dmp_test.cc
  trajectory_test.cc
)
target_link_libraries(tb_motion_dmp_tests PRIVATE tb_motion tb_test_alloc)

# tests for engine/motion (periodic motions: Fourier series, DTW, SODTW)
tb_add_test_executable(tb_motion_series_tests
  dtw_test.cc
  fourier_test.cc
  sodtw_test.cc
)
target_link_libraries(tb_motion_series_tests PRIVATE tb_motion tb_test_alloc)
