# Peers of lieslam's benchmarks, built on their own against installed
# libraries so that lieslam's own build never depends on them:
#   cmake -S bench/peers -B BUILD -DCMAKE_PREFIX_PATH=GTSAM_PREFIX
#   cmake --build BUILD
# bench/peers/run_gtsam_euroc.sh does this and runs the EuRoC comparison.
cmake_minimum_required(VERSION 3.16)
project(lieslam_peers LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(GTSAM REQUIRED)

add_executable(gtsam_euroc gtsam_euroc.cc)
target_link_libraries(gtsam_euroc PRIVATE gtsam)
# The installed libraries' folder (GTSAMConfig.cmake sits in lib/cmake/GTSAM),
# so the program runs without LD_LIBRARY_PATH. An old-style RPATH rather than
# a RUNPATH: the installed libgtsam carries no search path of its own, and
# only an RPATH also serves the libraries it needs in turn (its cephes).
get_filename_component(gtsam_lib_dir "${GTSAM_DIR}/../.." ABSOLUTE)
set_target_properties(gtsam_euroc PROPERTIES BUILD_RPATH "${gtsam_lib_dir}"
                                             INSTALL_RPATH "${gtsam_lib_dir}")
target_link_options(gtsam_euroc PRIVATE "LINKER:--disable-new-dtags")
