cmake_minimum_required(VERSION 3.16)
project(lieslam VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LIESLAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIESLAM_PRECOMPILED_HEADERS
  "Precompile Eigen, Ceres (and GoogleTest for the tests) once per build" ON)
option(LIESLAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python package (python/): on when Debian's pybind11 is found, except in
# sanitized builds (an instrumented extension module would need the
# sanitizer runtimes preloaded into the interpreter). The static libraries
# then compile as position-independent code, to link into the module.
# Debian's numpy, pytest and pybind11 serve /usr/bin/python3, not whatever
# interpreter a version manager puts first on PATH.
if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python of the package")
endif()
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT LIESLAM_SANITIZE)
  set(lieslam_python_default ON)
else()
  set(lieslam_python_default OFF)
endif()
option(LIESLAM_PYTHON "Build the Python package lieslam (pybind11)"
  ${lieslam_python_default})
if(LIESLAM_PYTHON)
  # -fPIC for every target, not CMAKE_POSITION_INDEPENDENT_CODE: that gives
  # the programs -fPIE, and the one precompiled header (built with a
  # library) would then be refused by them.
  add_compile_options(-fPIC)
endif()
# Eigen stops assuming that malloc is 16-byte aligned when it sees
# __SANITIZE_ADDRESS__ and switches to its own over-allocating aligned
# malloc, whose free cannot release the Eigen matrices that the (uninstrumented)
# libceres allocated with plain malloc, for example ceres::GradientChecker's
# results. ASan's malloc is 16-byte aligned on x86-64 (docs/RELIABILITY.md), so
# the sanitized builds keep the assumption and with it libceres's Eigen ABI.
set(LIESLAM_SANITIZER_EIGEN_ABI EIGEN_MALLOC_ALREADY_ALIGNED=1)
if(LIESLAM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_compile_definitions(${LIESLAM_SANITIZER_EIGEN_ABI})
  add_link_options(-fsanitize=address,undefined)
endif()
option(LIESLAM_FUZZ
  "Build the libFuzzer targets of tests/fuzz with ASan and UBSan (clang only)"
  OFF)
if(LIESLAM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LIESLAM_FUZZ=ON needs clang for libFuzzer, but the "
      "compiler is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}: configure a "
      "separate build directory with -DCMAKE_CXX_COMPILER=clang++-14 "
      "(scripts/fuzz.sh does)")
  endif()
  # Coverage instrumentation everywhere; the fuzzer's main only in the
  # targets (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
    -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_definitions(${LIESLAM_SANITIZER_EIGEN_ABI})
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

find_package(Ceres 2.1 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Spectra (Debian's libspectra-dev, header-only): Lanczos eigensolvers for
# the pose-graph certificate (src/pgo/certification.cc).
find_path(LIESLAM_SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)
find_package(gflags REQUIRED)
find_package(glog REQUIRED)

add_compile_options(-Wall -Wextra)

# Compiler cache: rebuilds after small changes take seconds. With the
# precompiled headers ccache needs these sloppiness settings to cache the
# compilations that use them (its manual, "Precompiled headers"): the header
# is built anew in every build folder, so its time stamps are always recent.
find_program(LIESLAM_CCACHE ccache)
if(LIESLAM_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  if(LIESLAM_PRECOMPILED_HEADERS)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
      CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
      ${LIESLAM_CCACHE})
  else()
    set(CMAKE_CXX_COMPILER_LAUNCHER ${LIESLAM_CCACHE})
  endif()
endif()

# The modules and their targets (docs/ARCHITECTURE.md). Public headers live
# in include/lieslam/<module>/ and are included as "lieslam/<module>/x.h";
# implementations and private headers in src/<module>/ (the private ones
# included as "src/<module>/x.h"), factor implementations in factors/.

# lie: Lie groups and Ceres manifolds, header-only.
add_library(lieslam_lie INTERFACE)
target_include_directories(lieslam_lie INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lieslam_lie INTERFACE Eigen3::Eigen Ceres::ceres)

# factors: cost functions, one per file.
file(GLOB LIESLAM_FACTOR_SOURCES CONFIGURE_DEPENDS factors/*.cc)
add_library(lieslam_factors STATIC ${LIESLAM_FACTOR_SOURCES})
target_link_libraries(lieslam_factors PUBLIC lieslam_lie)

# CHOLMOD (SuiteSparse, Ceres's sparse Cholesky): the METIS block ordering of
# the pose graphs and the stand-alone factorization timing of the benchmarks.
include(cmake/lieslamCholmod.cmake)

# models, solver, pgo, imu, gyro_velocity, io: the back end.
file(GLOB_RECURSE LIESLAM_CORE_SOURCES CONFIGURE_DEPENDS src/*.cc)
add_library(lieslam_core STATIC ${LIESLAM_CORE_SOURCES})
target_include_directories(lieslam_core PRIVATE ${PROJECT_SOURCE_DIR} ${LIESLAM_SPECTRA_INCLUDE_DIR})
target_link_libraries(lieslam_core PUBLIC lieslam_factors glog::glog
  PRIVATE lieslam::cholmod ${CMAKE_DL_LIBS})
if(LIESLAM_SANITIZE)
  # The instrumented static libraries need the sanitizer runtimes in every
  # program that links them, downstream projects included (exported).
  target_link_options(lieslam_core INTERFACE -fsanitize=address,undefined)
endif()
target_compile_definitions(lieslam_core PRIVATE
  LIESLAM_VERSION="${PROJECT_VERSION}")

add_library(lieslam INTERFACE)
target_link_libraries(lieslam INTERFACE lieslam_core)
add_library(lieslam::lieslam ALIAS lieslam)

# studies: the thesis reproductions (Monte Carlo, basin study); bench: the
# performance models, stand-alone factorization timing, Ceres-example
# baseline and the installation self-check. Both serve the command-line tool
# and the tests and are not installed; their headers are included as
# "studies/x.h" and "bench/x.h".
file(GLOB LIESLAM_STUDY_SOURCES CONFIGURE_DEPENDS studies/*.cc)
add_library(lieslam_studies STATIC ${LIESLAM_STUDY_SOURCES})
target_include_directories(lieslam_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lieslam_studies PUBLIC lieslam_core)
file(GLOB LIESLAM_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cc)
add_library(lieslam_bench STATIC ${LIESLAM_BENCH_SOURCES})
target_include_directories(lieslam_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lieslam_bench PUBLIC lieslam_core
  PRIVATE lieslam::cholmod)

# The command-line tool.
file(GLOB LIESLAM_APP_SOURCES CONFIGURE_DEPENDS apps/*.cc)
add_executable(lieslam_cli ${LIESLAM_APP_SOURCES})
set_target_properties(lieslam_cli PROPERTIES OUTPUT_NAME lieslam)
target_include_directories(lieslam_cli PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lieslam_cli PRIVATE lieslam_studies lieslam_bench gflags)
# CHOLMOD's BLAS-3 calls (dgemm_, dsyrk_, dtrsm_) bind to the first BLAS the
# dynamic loader meets. Debian's Ceres (a static library) brings ATLAS's
# libf77blas into the link, which then served those symbols ahead of the
# libblas.so.3 that CHOLMOD itself needs; linking libblas.so.3 into the
# program first makes the Debian BLAS alternative serve them, OpenBLAS once
# scripts/install_deps.sh has installed it
# (docs/notebook/2026-12-13-factorization-blas.md, "BLAS").
# The Python extension module needs the same: the marginals look dgemm_ up
# in the caller's scope, which for a module is its own dependencies.
find_library(LIESLAM_BLAS_LIBRARY NAMES libblas.so.3 blas)
function(lieslam_link_blas_first target)
  if(LIESLAM_BLAS_LIBRARY)
    target_link_libraries(${target} PRIVATE
      "-Wl,--push-state,--no-as-needed" ${LIESLAM_BLAS_LIBRARY}
      "-Wl,--pop-state")
  endif()
endfunction()
lieslam_link_blas_first(lieslam_cli)

# Precompiled headers: Eigen and ceres/ceres.h take about 3 s to parse in
# every translation unit, a third of the command-line tool's compile time
# (docs/PERFORMANCE.md, "Compile time"). One header for all targets (they
# share the compile options), built with lieslam_factors. The public headers
# still include what they use (tests/install compiles each one alone).
set(LIESLAM_PRECOMPILED_HEADER_LIST <cmath> <memory> <string> <vector>
  <Eigen/Core> <Eigen/Geometry> <ceres/ceres.h>)
if(LIESLAM_PRECOMPILED_HEADERS)
  target_precompile_headers(lieslam_factors PRIVATE ${LIESLAM_PRECOMPILED_HEADER_LIST})
  foreach(target lieslam_core lieslam_studies lieslam_bench lieslam_cli)
    target_precompile_headers(${target} REUSE_FROM lieslam_factors)
  endforeach()
endif()

# The Python package: the extension module _lieslam and python/lieslam/
# (with its type stubs), importable from the build tree with
# PYTHONPATH=build/python.
if(LIESLAM_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB LIESLAM_PYTHON_SOURCES CONFIGURE_DEPENDS python/*.cc)
  pybind11_add_module(lieslam_python ${LIESLAM_PYTHON_SOURCES})
  set_target_properties(lieslam_python PROPERTIES OUTPUT_NAME _lieslam
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/lieslam)
  target_include_directories(lieslam_python PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(lieslam_python PRIVATE lieslam_core lieslam_studies)
  lieslam_link_blas_first(lieslam_python)
  foreach(file __init__.py _lieslam.pyi py.typed)
    configure_file(python/lieslam/${file}
      ${PROJECT_BINARY_DIR}/python/lieslam/${file} COPYONLY)
  endforeach()
  # Debian's layout: lib/python3.X/dist-packages under the prefix, which
  # /usr/bin/python3 searches for the prefix /usr/local (the default).
  execute_process(COMMAND ${PYTHON_EXECUTABLE} -c
    "import sys; print('lib/python%d.%d/dist-packages' % sys.version_info[:2])"
    OUTPUT_VARIABLE lieslam_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(LIESLAM_PYTHON_INSTALL_DIR ${lieslam_python_site} CACHE STRING
    "where cmake --install puts the Python package, relative to the prefix")
  install(TARGETS lieslam_python
    LIBRARY DESTINATION ${LIESLAM_PYTHON_INSTALL_DIR}/lieslam)
  install(FILES python/lieslam/__init__.py python/lieslam/_lieslam.pyi
    python/lieslam/py.typed DESTINATION ${LIESLAM_PYTHON_INSTALL_DIR}/lieslam)
endif()

if(LIESLAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LIESLAM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation and the CMake package config (find_package(lieslam)).
install(DIRECTORY include/lieslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES cmake/lieslamCholmod.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lieslam)
install(TARGETS lieslam lieslam_lie lieslam_factors lieslam_core
  EXPORT lieslamTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lieslam_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT lieslamTargets NAMESPACE lieslam::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lieslam)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lieslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/lieslamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lieslam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lieslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lieslamConfig.cmake
  ${PROJECT_BINARY_DIR}/lieslamConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lieslam)
