# A downstream project: find_package(lieslam) after cmake --install.
cmake_minimum_required(VERSION 3.16)
project(lieslam_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(lieslam REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE lieslam::lieslam)
