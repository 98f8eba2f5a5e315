# The Python package's tests (pytest, Debian's python3-pytest), one CTest per
# file, run by the package's own interpreter (TB_PYTHON3) on the package the
# build made (build/python); each compares with the CLI twin (the teachbench
# executable) or a hand calculation. The examples of python/examples/ run
# here too, headless (matplotlib's Agg), writing their PNGs into the build.
set(TB_PYTHON_TEST_ENV
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "TB_TEACHBENCH_EXE=$<TARGET_FILE:teachbench>"
  "TB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")
foreach(t import simulation dmp workflows ami recording)
  add_test(NAME tb_python_${t}
    COMMAND ${TB_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py)
  set_tests_properties(tb_python_${t} PROPERTIES ENVIRONMENT "${TB_PYTHON_TEST_ENV}" TIMEOUT 900 LABELS python)
endforeach()
foreach(ex learn_dmp bed_bathing_taus read_recording ami_adapt)
  add_test(NAME tb_python_example_${ex}
    COMMAND ${TB_PYTHON3} ${PROJECT_SOURCE_DIR}/python/examples/${ex}.py --out ${CMAKE_CURRENT_BINARY_DIR}/examples)
  set_tests_properties(tb_python_example_${ex} PROPERTIES ENVIRONMENT "${TB_PYTHON_TEST_ENV}" TIMEOUT 900 LABELS python)
endforeach()
