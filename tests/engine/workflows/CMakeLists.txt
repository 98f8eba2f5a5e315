add_subdirectory(bed_bathing)
add_subdirectory(teachme)
add_subdirectory(ami)
