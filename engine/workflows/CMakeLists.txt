# One folder per workflow, each the same shape (docs/adding_a_workflow.md): a
# Task run by the one runner (engine/runner), its replay-script driver, its
# session file, its metrics. `tb_workflows` links them all and registers
# their drivers (RegisterWorkflows).
add_subdirectory(bed_bathing)
add_subdirectory(teachme)
add_subdirectory(ami)

add_library(tb_workflows STATIC workflows.cc)
target_link_libraries(tb_workflows PUBLIC tb_bed_bathing tb_teachme tb_ami)
