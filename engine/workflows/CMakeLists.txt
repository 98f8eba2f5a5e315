# One folder per workflow, each the same shape (docs/adding_a_workflow.md): a
# Task run by the one runner (engine/runner), its config and session files,
# its metrics. `tb_workflows` links them all and registers their tasks.
add_subdirectory(bed_bathing)

add_library(tb_workflows INTERFACE)
target_link_libraries(tb_workflows INTERFACE tb_bed_bathing)
