# Tests of USER-LUBROUGH: GoogleTest units of the law headers, pytest of the Python tools, LAMMPS-driven
# tests (through build/lmp, mpirun and the Python module). Run: ctest --test-dir build
find_package(GTest CONFIG QUIET)
if(NOT GTest_FOUND)
  find_package(GTest QUIET)
endif()
if(NOT TARGET GTest::gtest_main)
  message(FATAL_ERROR "GoogleTest not found: install Debian's 'googletest libgtest-dev libgmock-dev' "
    "(bash tools/setup-debian.sh)")
endif()
find_program(MPIEXEC_PROG NAMES mpirun mpiexec REQUIRED)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy, scipy, yaml"
  RESULT_VARIABLE _pyok OUTPUT_QUIET ERROR_QUIET)
if(NOT _pyok EQUAL 0)
  message(FATAL_ERROR "${Python3_EXECUTABLE} lacks pytest/numpy/scipy/yaml: install Debian's "
    "'python3-pytest python3-numpy python3-scipy python3-yaml' (bash tools/setup-debian.sh)")
endif()

# --- (a) unit tests of the LAMMPS-free law headers
add_executable(test_law unit/test_law.cpp)
target_include_directories(test_law PRIVATE ${LUBROUGH_PKG_DIR})
target_link_libraries(test_law PRIVATE GTest::gtest_main)
target_compile_options(test_law PRIVATE ${LUBROUGH_SIMD_FLAGS})    # as the pair style's force loops (batched law)
add_test(NAME unit.law COMMAND test_law)

add_executable(lubrough_law_driver unit/law_driver.cpp)
target_include_directories(lubrough_law_driver PRIVATE ${LUBROUGH_PKG_DIR})

# --- environment of every Python-based test: the project's interpreter, module and binaries
set(_pyenv
  "PYTHONPATH=${CMAKE_BINARY_DIR}/python:${CMAKE_SOURCE_DIR}/tools"
  "LUBROUGH_LMP=$<TARGET_FILE:lmp>"
  "LUBROUGH_LAW_DRIVER=$<TARGET_FILE:lubrough_law_driver>"
  "LUBROUGH_MPIEXEC=${MPIEXEC_PROG}"
  "LUBROUGH_PYTHON=${Python3_EXECUTABLE}"
  "LUBROUGH_BUILD_DIR=${CMAKE_BINARY_DIR}" "LUBROUGH_CMAKE=${CMAKE_COMMAND}"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1" "OMP_NUM_THREADS=1"
  "MPLBACKEND=Agg")

# one ctest per pytest file; pytest's exit code 5 ("no tests collected") fails the test on purpose
file(GLOB _pyfiles CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py
                                     ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_*.py
                                     ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_*.py
                                     ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_*.py)
foreach(_f ${_pyfiles})
  get_filename_component(_name ${_f} NAME_WE)
  get_filename_component(_dir ${_f} DIRECTORY)
  get_filename_component(_group ${_dir} NAME)
  string(REPLACE "test_" "" _short ${_name})
  add_test(NAME ${_group}.${_short}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider -rfE ${_f}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(${_group}.${_short} PROPERTIES ENVIRONMENT "${_pyenv}")
  if(_name MATCHES "mpi|continuation|fabric")
    set_tests_properties(${_group}.${_short} PROPERTIES PROCESSORS 2)
  endif()
endforeach()
