# The workflows, one folder each (a Task, its driver, its session file, its metrics).
add_subdirectory(ami)
