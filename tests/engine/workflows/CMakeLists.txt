add_subdirectory(ami)
