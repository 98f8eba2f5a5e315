# One folder per workflow (seed papers: teachme = workflow A).
add_subdirectory(teachme)
