# Recordings: the folder format, the writer used while simulating, the reader,
# and the CSV / HDF5 (robomimic) / JSON exporters.
find_package(HDF5 REQUIRED COMPONENTS C)

add_library(tb_recording STATIC
  export.cc
  recording.cc
  recording_format.cc
  recording_writer.cc
)
target_link_libraries(tb_recording
  PUBLIC tb_core Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)
if(TARGET HDF5::HDF5)
  target_link_libraries(tb_recording PRIVATE HDF5::HDF5)
else()
  target_include_directories(tb_recording PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(tb_recording PRIVATE ${HDF5_C_LIBRARIES})
  target_compile_definitions(tb_recording PRIVATE ${HDF5_DEFINITIONS})
endif()
