# LubRough: LAMMPS 4 Feb 2025 with the USER-LUBROUGH package compiled in (a "superbuild").
#
#   cmake -S . -B build [-DLAMMPS_SOURCE_DIR=<LAMMPS tree>]   # default: tools/fetch-lammps.sh's cache
#   cmake --build build -j2
#
# Outputs: build/lmp, build/liblammps.so, build/python/lammps (the LAMMPS Python module with the library
# beside it), and the test programs under build/tests.
#
#   cmake --install build --prefix P    # P/bin/lmp, P/lib/liblammps.so*, P/lib/python3/dist-packages/lammps
cmake_minimum_required(VERSION 3.18)
project(lubrough CXX)

set(LUBROUGH_LAMMPS_VERSION "4 Feb 2025")
set(LUBROUGH_PKG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src/USER-LUBROUGH)

# ---------------------------------------------------------------------------------------------------
# The LAMMPS tree: given, or the verified Debian source in the cache of tools/fetch-lammps.sh
# ---------------------------------------------------------------------------------------------------
if(DEFINED ENV{LUBROUGH_CACHE})
  set(_cache "$ENV{LUBROUGH_CACHE}")
elseif(DEFINED ENV{XDG_CACHE_HOME})
  set(_cache "$ENV{XDG_CACHE_HOME}/lubrough")
else()
  set(_cache "$ENV{HOME}/.cache/lubrough")
endif()
set(LAMMPS_SOURCE_DIR "${_cache}/lammps-4Feb2025" CACHE PATH
    "Top of a LAMMPS ${LUBROUGH_LAMMPS_VERSION} source tree (the directory holding src/ and cmake/)")

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/version.h" OR NOT EXISTS "${LAMMPS_SOURCE_DIR}/cmake/CMakeLists.txt")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' is not a LAMMPS source tree "
    "(no src/version.h or cmake/CMakeLists.txt). Run 'bash tools/fetch-lammps.sh' to obtain Debian's "
    "lammps 20250204+dfsg.1-2 source, or pass -DLAMMPS_SOURCE_DIR=<top of a LAMMPS ${LUBROUGH_LAMMPS_VERSION} tree>.")
endif()
file(STRINGS "${LAMMPS_SOURCE_DIR}/src/version.h" _verline REGEX "define LAMMPS_VERSION ")
string(REGEX REPLACE ".*LAMMPS_VERSION \"([^\"]*)\".*" "\\1" _lammps_version "${_verline}")
if(NOT _lammps_version STREQUAL LUBROUGH_LAMMPS_VERSION)
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' holds LAMMPS version '${_lammps_version}', "
    "but USER-LUBROUGH is tested only with LAMMPS '${LUBROUGH_LAMMPS_VERSION}'. Use that version "
    "('bash tools/fetch-lammps.sh' obtains it).")
endif()
message(STATUS "LubRough: LAMMPS ${_lammps_version} from ${LAMMPS_SOURCE_DIR}")

# ---------------------------------------------------------------------------------------------------
# System dependencies: say which Debian package is missing
# ---------------------------------------------------------------------------------------------------
find_package(MPI QUIET COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "MPI not found: install Debian's 'libopenmpi-dev openmpi-bin' (bash tools/setup-debian.sh)")
endif()
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  message(FATAL_ERROR "Eigen3 not found: install Debian's 'libeigen3-dev' (bash tools/setup-debian.sh)")
endif()

# The Python interpreter that has Debian's numpy/scipy/MDAnalysis (not whatever is first on PATH).
if(NOT Python3_EXECUTABLE)
  foreach(_py /usr/bin/python3 python3)
    execute_process(COMMAND ${_py} -c "import numpy, scipy, pytest" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(Python3_EXECUTABLE ${_py})
      break()
    endif()
  endforeach()
endif()
if(NOT Python3_EXECUTABLE)
  message(FATAL_ERROR "No Python 3 with numpy, scipy and pytest found: install Debian's 'python3-numpy "
    "python3-scipy python3-pytest' (bash tools/setup-debian.sh) or pass -DPython3_EXECUTABLE=<python>")
endif()
set(Python3_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "Python with numpy/scipy/pytest" FORCE)
set(Python_EXECUTABLE ${Python3_EXECUTABLE} CACHE FILEPATH "Python used by LAMMPS' CMake" FORCE)
message(STATUS "LubRough: Python ${Python3_EXECUTABLE}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM} CACHE STRING "" FORCE)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM} CACHE STRING "" FORCE)
endif()

# ---------------------------------------------------------------------------------------------------
# LAMMPS settings: MPI, OpenMP, shared library, Release; only core + GRANULAR + COLLOID
# ---------------------------------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(BUILD_MPI ON CACHE BOOL "" FORCE)
set(BUILD_OMP ON CACHE BOOL "" FORCE)
set(BUILD_SHARED_LIBS ON CACHE BOOL "" FORCE)
set(PKG_GRANULAR ON CACHE BOOL "" FORCE)
set(PKG_COLLOID ON CACHE BOOL "" FORCE)
set(DOWNLOAD_POTENTIALS OFF CACHE BOOL "" FORCE)
set(ENABLE_TESTING OFF CACHE BOOL "" FORCE)
set(WITH_JPEG OFF CACHE BOOL "" FORCE)
set(WITH_PNG OFF CACHE BOOL "" FORCE)
set(WITH_FFMPEG OFF CACHE BOOL "" FORCE)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Register the package's styles before LAMMPS generates its style_*.h headers.
list(APPEND CMAKE_MODULE_PATH ${LAMMPS_SOURCE_DIR}/cmake/Modules)
include(StyleHeaderUtils)
RegisterStyles(${LUBROUGH_PKG_DIR})

add_subdirectory(${LAMMPS_SOURCE_DIR}/cmake ${CMAKE_CURRENT_BINARY_DIR}/lammps)

file(GLOB LUBROUGH_SOURCES CONFIGURE_DEPENDS ${LUBROUGH_PKG_DIR}/[^.]*.cpp)
list(FILTER LUBROUGH_SOURCES EXCLUDE REGEX ".*plugin\\.cpp$")
target_sources(lammps PRIVATE ${LUBROUGH_SOURCES})
# The batched law (lubrough_batch_law.h) is vectorised only where sqrt() need not set errno and
# floating-point operations may be evaluated speculatively (both sides of a select); neither
# changes a result (IEEE arithmetic either way; LAMMPS runs without floating-point traps).
# Contraction into fused multiply-adds is off (-ffp-contract=off), so every operation is rounded
# as written and every vector width gives the same bits. LUBROUGH_SIMD=AUTO (default): compiled
# for AVX2 (4 doubles per instruction) where the build machine has it, else SSE2 (2), plus (GCC,
# x86-64) a second instance of the batched loop for AVX-512 (8) that pair lubrough calls where the
# processor it runs on has it (so the same build runs under valgrind, which does not decode
# AVX-512, and on machines without it); AVX2 or SSE2: that width only.
set(LUBROUGH_SIMD AUTO CACHE STRING "Vectorise pair lubrough's batched law: AUTO, AVX2 or SSE2")
set_property(CACHE LUBROUGH_SIMD PROPERTY STRINGS AUTO AVX2 SSE2)
if(DEFINED LUBROUGH_AVX2 AND NOT LUBROUGH_AVX2 STREQUAL "AUTO")
  message(FATAL_ERROR "LUBROUGH_AVX2 is replaced by LUBROUGH_SIMD (AUTO, AVX2 or SSE2): "
    "pass -DLUBROUGH_SIMD=AVX2 instead of -DLUBROUGH_AVX2=ON, -DLUBROUGH_SIMD=SSE2 instead of OFF")
endif()
if(NOT LUBROUGH_SIMD MATCHES "^(AUTO|AVX2|SSE2)$")
  message(FATAL_ERROR "LUBROUGH_SIMD is '${LUBROUGH_SIMD}': use AUTO, AVX2 or SSE2")
endif()
set(LUBROUGH_SIMD_FLAGS "")
set(LUBROUGH_SIMD_WIDTH SSE2)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(LUBROUGH_SIMD_FLAGS -fno-math-errno -fno-trapping-math -ffp-contract=off)
  if(LUBROUGH_SIMD STREQUAL "AUTO")
    include(CheckCXXSourceRuns)
    set(CMAKE_REQUIRED_FLAGS "-mavx2")
    check_cxx_source_runs("
      #include <immintrin.h>
      int main() {
        if (!__builtin_cpu_supports(\"avx2\")) return 1;
        double o[4];
        _mm256_storeu_pd(o, _mm256_add_pd(_mm256_set1_pd(1.0), _mm256_set1_pd(1.0)));
        return o[3] == 2.0 ? 0 : 1;
      }" LUBROUGH_HOST_AVX2)
    unset(CMAKE_REQUIRED_FLAGS)
    if(LUBROUGH_HOST_AVX2)
      set(LUBROUGH_SIMD_WIDTH AVX2)
    endif()
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
      list(APPEND LUBROUGH_SIMD_FLAGS -DLUBROUGH_WIDE_SIMD)
      set(LUBROUGH_SIMD_WIDTH "${LUBROUGH_SIMD_WIDTH}+AVX512")
    endif()
  elseif(LUBROUGH_SIMD STREQUAL "AVX2")
    set(LUBROUGH_SIMD_WIDTH AVX2)
  endif()
  if(LUBROUGH_SIMD_WIDTH MATCHES "^AVX2")
    list(APPEND LUBROUGH_SIMD_FLAGS -mavx2)
  endif()
  # the files of pair lubrough whose laws must give the same bits: the force loops (the batched law,
  # its wide instance, the generic and plain kernels), single() and the stable-step estimate
  foreach(_src pair_lubrough.cpp pair_lubrough_compute.cpp pair_lubrough_timestep.cpp)
    set_source_files_properties(${LUBROUGH_PKG_DIR}/${_src} TARGET_DIRECTORY lammps
      PROPERTIES COMPILE_OPTIONS "${LUBROUGH_SIMD_FLAGS}")
  endforeach()
endif()
# (read back by bench/run.py, which says which width a measured build used)
set(LUBROUGH_SIMD_WIDTH ${LUBROUGH_SIMD_WIDTH} CACHE INTERNAL "vector width of the batched law")
set(_wide_note "")
if(LUBROUGH_SIMD_WIDTH MATCHES "\\+AVX512")
  set(_wide_note " (+AVX512: where the processor running it has it)")
endif()
message(STATUS "LubRough: batched law compiled for ${LUBROUGH_SIMD_WIDTH}${_wide_note} with "
  "'${LUBROUGH_SIMD_FLAGS}'")
target_include_directories(lammps PRIVATE ${LUBROUGH_PKG_DIR})
target_link_libraries(lammps PRIVATE Eigen3::Eigen)

# Configure-time assertion: every style header of the package is in the generated style headers.
option(LUBROUGH_STYLE_CHECK "Check that the package's styles are registered in LAMMPS' style headers" ON)
if(LUBROUGH_STYLE_CHECK)
  set(_styledir ${CMAKE_CURRENT_BINARY_DIR}/lammps/styles)
  set(_nstyles 0)
  foreach(_kind PAIR FIX COMPUTE)
    string(TOLOWER ${_kind} _lkind)
    file(GLOB _hdrs ${LUBROUGH_PKG_DIR}/${_lkind}_*.h)
    foreach(_h ${_hdrs})
      file(STRINGS ${_h} _isstyle REGEX "^#ifdef ${_kind}_CLASS")
      if(_isstyle)
        get_filename_component(_base ${_h} NAME)
        file(STRINGS ${_styledir}/style_${_lkind}.h _inc REGEX "#include \"${_base}\"")
        if(NOT _inc)
          message(FATAL_ERROR "Style header ${_base} of USER-LUBROUGH is not registered in "
            "${_styledir}/style_${_lkind}.h: LAMMPS' RegisterStyles()/GenerateStyleHeaders() internals "
            "changed. The package would build without its ${_lkind} style.")
        endif()
        math(EXPR _nstyles "${_nstyles}+1")
      endif()
    endforeach()
  endforeach()
  if(_nstyles EQUAL 0)
    message(FATAL_ERROR "No pair/fix/compute style headers found in ${LUBROUGH_PKG_DIR}")
  endif()
  message(STATUS "LubRough: ${_nstyles} package styles registered in the LAMMPS style headers")
endif()

# ---------------------------------------------------------------------------------------------------
# LAMMPS Python module without PyPI: build/python/lammps with liblammps.so beside it
# ---------------------------------------------------------------------------------------------------
set(LUBROUGH_PYDIR ${CMAKE_CURRENT_BINARY_DIR}/python)
add_custom_target(lammps-python ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${LAMMPS_SOURCE_DIR}/python/lammps ${LUBROUGH_PYDIR}/lammps
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:lammps> ${LUBROUGH_PYDIR}/lammps/liblammps.so
  DEPENDS lammps
  COMMENT "LAMMPS Python module in ${LUBROUGH_PYDIR}")

# ---------------------------------------------------------------------------------------------------
# Install (cmake --install build --prefix P): LAMMPS' own rules put P/bin/lmp, P/lib/liblammps.so*
# (and its headers, man page, bench and potentials under P/share/lammps); ours make the result
# relocatable and add the Python module. LAMMPS' install-python target runs pip, which needs PyPI.
# ---------------------------------------------------------------------------------------------------
# lmp finds the library relative to itself ($ORIGIN/../lib): no LD_LIBRARY_PATH, any prefix, and a
# prefix that is moved as a whole still works.
file(RELATIVE_PATH _bin2lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(lmp PROPERTIES INSTALL_RPATH "\$ORIGIN/${_bin2lib}")
# The Python module in P/<dir>/lammps, Debian's site-directory naming (lib/python3/dist-packages) by
# default, with a relative link lammps/liblammps.so -> P/lib/liblammps.so.0: the module loads the
# library beside itself before it tries the system's search path.
set(LUBROUGH_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where 'cmake --install' puts the LAMMPS Python module, relative to the prefix")
install(DIRECTORY ${LAMMPS_SOURCE_DIR}/python/lammps DESTINATION ${LUBROUGH_PYTHON_INSTALL_DIR}
  PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
# Its distribution metadata, the version that the module checks against the library's
# (lammps.__version__; without it the module takes the version of any other 'lammps' distribution on
# sys.path, e.g. Debian's python3-lammps 20210929, and refuses to start).
set(LUBROUGH_LAMMPS_PYVERSION 2025.2.4)    # LUBROUGH_LAMMPS_VERSION as the module writes it
set(_distinfo ${CMAKE_CURRENT_BINARY_DIR}/lammps-${LUBROUGH_LAMMPS_PYVERSION}.dist-info)
file(WRITE ${_distinfo}/METADATA
  "Metadata-Version: 2.1\nName: lammps\nVersion: ${LUBROUGH_LAMMPS_PYVERSION}\n"
  "Summary: LAMMPS ${LUBROUGH_LAMMPS_VERSION} Python module (with USER-LUBROUGH), installed by CMake\n")
file(WRITE ${_distinfo}/INSTALLER "cmake\n")
install(DIRECTORY ${_distinfo} DESTINATION ${LUBROUGH_PYTHON_INSTALL_DIR})
install(CODE "
  set(_pydir \"${LUBROUGH_PYTHON_INSTALL_DIR}\")
  if(NOT IS_ABSOLUTE \"\${_pydir}\")
    set(_pydir \"\${CMAKE_INSTALL_PREFIX}/\${_pydir}\")
  endif()
  file(RELATIVE_PATH _rel \"\${_pydir}/lammps\"
       \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/$<TARGET_SONAME_FILE_NAME:lammps>\")
  set(_link \"\$ENV{DESTDIR}\${_pydir}/lammps/liblammps.so\")
  message(STATUS \"Installing: \${_link} -> \${_rel}\")
  file(CREATE_LINK \"\${_rel}\" \"\${_link}\" SYMBOLIC)
")

# ---------------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------------
enable_testing()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
