add_subdirectory(teachme)
