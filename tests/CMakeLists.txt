# Tests mirror the sources: tests/engine/<module>/x_test.cc tests engine/<module>/x.cc.
# Engine test executables link no GL; UI tests run headless under EGL.
set(TB_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# One precompiled header (gtest + Eigen) shared by every test executable:
# those two dominate the compile time of the tests.
add_library(tb_test_pch STATIC pch.cc)
target_link_libraries(tb_test_pch PRIVATE GTest::gtest Eigen3::Eigen)
target_compile_definitions(tb_test_pch PRIVATE
  TB_ASSETS_DIR="${TB_ASSETS_DIR}" TB_TEST_DATA_DIR="${TB_TEST_DATA_DIR}" TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_precompile_headers(tb_test_pch PRIVATE <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <string> <vector>)

function(tb_add_test_executable name)
  add_executable(${name} ${ARGN})
  target_precompile_headers(${name} REUSE_FROM tb_test_pch)
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/common/
  target_compile_definitions(${name} PRIVATE
    TB_ASSETS_DIR="${TB_ASSETS_DIR}"
    TB_TEST_DATA_DIR="${TB_TEST_DATA_DIR}"
    TB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # what the GUI writes by default goes under the build folder, not the checkout's recordings/
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300
    ENVIRONMENT "TEACHBENCH_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}_output")
endfunction()

# One allocation counter for every "does not allocate" test (tests/common/alloc_counter.h):
# link tb_test_alloc into the test executable; it replaces malloc and operator new there.
add_library(tb_test_alloc STATIC common/alloc_counter.cc)
target_include_directories(tb_test_alloc PUBLIC ${PROJECT_SOURCE_DIR})
tb_add_test_executable(tb_test_common_tests common/alloc_counter_test.cc common/exec_test.cc)
target_link_libraries(tb_test_common_tests PRIVATE tb_test_alloc Eigen3::Eigen)

# A python3 that imports torch (Debian's python3-torch: /usr/bin/python3, which a
# pyenv python3 on PATH may hide) for the interop tests of every suite
# (learning, teachme, ami); without one they skip.
if(NOT TB_PYTHON3_TORCH)
  foreach(py /usr/bin/python3 python3)
    execute_process(COMMAND ${py} -c "import torch" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)
      set(TB_PYTHON3_TORCH ${py} CACHE STRING "python3 with torch for the learning interop tests" FORCE)
      break()
    endif()
  endforeach()
endif()

add_subdirectory(engine)
if(TB_BUILD_UI)
  add_subdirectory(ui)
  add_subdirectory(app)
endif()
if(TB_WITH_PYTHON)
  add_subdirectory(python)
endif()
