# bench/python_bench.py: the Python API's per-call overhead and its long calls
# as ratios against C++ in the same process (and the CLI), plus the Ctrl-C
# latency. Not a test: `cmake --build build --target tb_python_bench`.
if(TB_WITH_PYTHON)
  add_custom_target(tb_python_bench
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
            TB_TEACHBENCH_EXE=$<TARGET_FILE:teachbench> ${TB_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python_bench.py
    DEPENDS tb_python teachbench
    USES_TERMINAL)
endif()
