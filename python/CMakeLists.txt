# The Python package `import teachbench` (docs/python.md): pybind11 bindings, a
# thin layer over engine/ and the headless renderer, built into
# build/python/teachbench/ (the extension module _core, __init__.py, the type
# stubs). pybind11's headers are included by the files in src/ alone.
set(TB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/teachbench)

pybind11_add_module(tb_python_core MODULE NO_EXTRAS
  src/module.cc
  src/py_ami.cc
  src/py_dmp.cc
  src/py_recording.cc
  src/py_sim.cc
  src/py_workflows.cc
)
target_include_directories(tb_python_core PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tb_python_core PRIVATE tb_ui tb_engine nlohmann_json::nlohmann_json)
set_target_properties(tb_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${TB_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden)
# `replay(jobs=N)` runs its sweep points in worker processes of the teachbench
# executable, as `teachbench replay` does ($TB_TEACHBENCH_EXE says where else).
add_dependencies(tb_python_core teachbench)
target_compile_definitions(tb_python_core PRIVATE TB_TEACHBENCH_EXE="$<TARGET_FILE:teachbench>")

# The pure-Python part and the stubs, copied beside the extension module.
set(TB_PYTHON_FILES __init__.py __init__.pyi ami.pyi bed_bathing.pyi skeleton.pyi teachme.pyi py.typed)
set(TB_PYTHON_OUTPUTS "")
foreach(f ${TB_PYTHON_FILES})
  add_custom_command(OUTPUT ${TB_PYTHON_PACKAGE_DIR}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/teachbench/${f} ${TB_PYTHON_PACKAGE_DIR}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/teachbench/${f})
  list(APPEND TB_PYTHON_OUTPUTS ${TB_PYTHON_PACKAGE_DIR}/${f})
endforeach()
add_custom_target(tb_python ALL DEPENDS ${TB_PYTHON_OUTPUTS} tb_python_core)
