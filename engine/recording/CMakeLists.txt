# Recordings: the folder format, the writer used while simulating, the reader,
# and the CSV / HDF5 (robomimic) / JSON exporters.
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(tb_recording STATIC
  export.cc
  hdf5_file.cc
  recording.cc
  recording_format.cc
  recording_writer.cc
)
target_link_libraries(tb_recording
  PUBLIC tb_core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)

# HDF5 (and the ~25 libraries it pulls in) only in the module that
# hdf5_file.cc loads on the first HDF5 write: a process that writes none
# starts without them.
add_library(tb_recording_hdf5 MODULE hdf5_module.cc)
target_include_directories(tb_recording_hdf5 PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(tb_recording_hdf5 PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
if(TARGET HDF5::HDF5)
  target_link_libraries(tb_recording_hdf5 PRIVATE HDF5::HDF5)
else()
  target_include_directories(tb_recording_hdf5 PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(tb_recording_hdf5 PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(tb_recording_hdf5 PRIVATE ${HDF5_DEFINITIONS})
endif()
target_compile_definitions(tb_recording PRIVATE TB_RECORDING_HDF5_MODULE="$<TARGET_FILE:tb_recording_hdf5>")
# Whatever links tb_recording gets the module built too.
add_dependencies(tb_recording tb_recording_hdf5)
