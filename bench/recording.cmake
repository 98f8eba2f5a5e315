# Recording benchmarks: append overhead against filling a preallocated array,
# and CSV / HDF5 export throughput.
add_executable(tb_recording_bench ${CMAKE_CURRENT_LIST_DIR}/recording_bench.cc)
target_link_libraries(tb_recording_bench PRIVATE tb_recording benchmark::benchmark_main)
