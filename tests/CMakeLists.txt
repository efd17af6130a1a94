find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (numeric Jacobians through Plus, random states).
add_library(lieslam_testing INTERFACE)
target_include_directories(lieslam_testing INTERFACE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(lieslam_testing INTERFACE lieslam_studies lieslam_bench GTest::gmock
  GTest::gtest_main)

# The tests' precompiled header (the library's and GoogleTest's), owned by
# a target of its own so that building one test binary builds no other.
if(LIESLAM_PRECOMPILED_HEADERS)
  add_library(lieslam_test_pch OBJECT testing/precompiled_header.cc)
  target_link_libraries(lieslam_test_pch PRIVATE lieslam_testing)
  target_precompile_headers(lieslam_test_pch PRIVATE
    ${LIESLAM_PRECOMPILED_HEADER_LIST} <gmock/gmock.h> <gtest/gtest.h>)
endif()

# The external benchmark data (g2o/, starry_night/, euroc/;
# scripts/get_datasets.sh fetches it), which the tests find through $LIESLAM_DATA
# (tests/testing/data_folder.h); a test that needs a missing file skips.
set(LIESLAM_DATA "" CACHE PATH
  "benchmark data folder (g2o/, starry_night/, euroc/); empty: the CI layout's folder beside the clone if present, else data/external")
# Where CI lays the data, beside the clone.
set(lieslam_ci_data_folder ${PROJECT_SOURCE_DIR}/../shared/data)
if(LIESLAM_DATA)
  set(lieslam_data_folder ${LIESLAM_DATA})
elseif(IS_DIRECTORY ${lieslam_ci_data_folder})
  set(lieslam_data_folder ${lieslam_ci_data_folder})
else()
  set(lieslam_data_folder ${PROJECT_SOURCE_DIR}/data/external)
endif()
# For programs that run test binaries outside CTest (.ci/run's sanitizer
# stage): the folder the tests were configured with.
set(LIESLAM_DATA_FOLDER ${lieslam_data_folder} CACHE INTERNAL
  "the benchmark data folder the tests use")
if(CMAKE_VERSION VERSION_LESS 3.22)
  message(WARNING "CMake ${CMAKE_VERSION} < 3.22 has no ENVIRONMENT_MODIFICATION: "
    "the tests will not see LIESLAM_DATA and look in data/external only")
endif()

# One test binary per folder of tests/, each test file NAME_test.cc, its
# tests labelled with the folder (ctest -L, as .ci/run's sanitizer stage does).
# Tests run from the project root (relative paths such as data/ and
# scripts/), with $LIESLAM_BINARY the lieslam binary and $LIESLAM_DATA the
# benchmark data folder.
function(lieslam_add_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cc)
  if(sources)
    add_executable(${folder}_tests ${sources})
    target_link_libraries(${folder}_tests PRIVATE lieslam_testing)
    if(LIESLAM_PRECOMPILED_HEADERS)
      target_precompile_headers(${folder}_tests REUSE_FROM lieslam_test_pch)
    endif()
    gtest_discover_tests(${folder}_tests
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
      DISCOVERY_TIMEOUT 60
      # Not ENVIRONMENT "A=1;B=2": gtest_discover_tests flattens list values
      # of PROPERTIES (a known limitation of CMake's GoogleTest module), so the
      # second variable is
      # set through ENVIRONMENT_MODIFICATION (CMake 3.22).
      PROPERTIES ENVIRONMENT "LIESLAM_BINARY=$<TARGET_FILE:lieslam_cli>"
                 ENVIRONMENT_MODIFICATION "LIESLAM_DATA=set:${lieslam_data_folder}"
                 LABELS ${folder})
  endif()
endfunction()

file(GLOB folders RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder ${folders})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder} AND NOT folder STREQUAL "testing"
     AND NOT folder STREQUAL "corpus" AND NOT folder STREQUAL "install"
     AND NOT folder STREQUAL "fuzz" AND NOT folder STREQUAL "scripts")
    lieslam_add_test_folder(${folder})
  endif()
endforeach()

# The Python package's pytest suite (tests/python), against the build tree.
if(LIESLAM_PYTHON)
  add_test(NAME PythonPackage
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/python
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(PythonPackage PROPERTIES TIMEOUT 300 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LIESLAM_BINARY=$<TARGET_FILE:lieslam_cli>;LIESLAM_DATA=${lieslam_data_folder}")
  # The stubs type-check the example scripts (Debian's mypy), and the
  # example runs on a bundled graph.
  add_test(NAME PythonExampleTypes
    COMMAND ${PYTHON_EXECUTABLE} -m mypy --strict --cache-dir=/dev/null
            ${PROJECT_SOURCE_DIR}/scripts/examples/optimize_pose_graph.py
            ${PROJECT_SOURCE_DIR}/scripts/examples/six_approaches.py
            ${PROJECT_SOURCE_DIR}/scripts/bench_python.py
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME PythonExampleRuns
    COMMAND ${PYTHON_EXECUTABLE} scripts/examples/optimize_pose_graph.py
            data/g2o/sphere2500-cut.g2o ${CMAKE_CURRENT_BINARY_DIR}/example_graph.png
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME PythonSixApproachesExampleRuns
    COMMAND ${PYTHON_EXECUTABLE} scripts/examples/six_approaches.py
            ${CMAKE_CURRENT_BINARY_DIR}/example_six_approaches.png
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(PythonExampleTypes PythonExampleRuns
    PythonSixApproachesExampleRuns PROPERTIES
    TIMEOUT 120 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MYPYPATH=${PROJECT_BINARY_DIR}/python")
endif()

# cmake --install, then find_package(lieslam) from a downstream project.
add_test(NAME InstallAndFindPackage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR})
set_tests_properties(InstallAndFindPackage PROPERTIES TIMEOUT 900)

# scripts/get_datasets.sh, offline: --from fake folders built from the benchmark data.
add_test(NAME GetDatasetsScript
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/get_datasets_test.sh "${lieslam_data_folder}"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(GetDatasetsScript PROPERTIES TIMEOUT 60 LABELS scripts
  SKIP_REGULAR_EXPRESSION "SKIP: no reference data folder")
# Its euroc set, offline: --from a copy of $LIESLAM_DATA/euroc, checksum
# failures, and the download path on file:// zips; skips without the data.
add_test(NAME GetDatasetsEurocScript
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/get_datasets_euroc_test.sh
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(GetDatasetsEurocScript PROPERTIES TIMEOUT 180 LABELS scripts
  ENVIRONMENT "LIESLAM_DATA=${lieslam_data_folder}"
  SKIP_REGULAR_EXPRESSION "SKIP: ")
# scripts/slurm_montecarlo.sh's argument and array checks, with the array
# variables set by hand (scripts/check_sharding.sh runs it on a cluster).
add_test(NAME SlurmMonteCarloScript
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm_montecarlo_test.sh $<TARGET_FILE:lieslam_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(SlurmMonteCarloScript PROPERTIES TIMEOUT 60 LABELS scripts)
