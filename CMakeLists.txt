cmake_minimum_required(VERSION 3.25)
project(echelon VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Leader-follower formation control of wheeled robots over DDS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ECHELON_BUILD_TESTS "Build the test suite" ON)
option(ECHELON_BUILD_BENCH "Build the benchmarks" ON)

option(ECHELON_WERROR "Treat warnings as errors (scripts/setup.sh builds so)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(ECHELON_WERROR)
  add_compile_options(-Werror)
endif()

# Every dependency is a Debian 12 package (scripts/packages.txt).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
# Debian's mujoco config names /usr/include/libqhull_r/ (a package MuJoCo's C API does not
# need) as an include path, so the library is found directly instead.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(echelon::mujoco INTERFACE IMPORTED)
target_link_libraries(echelon::mujoco INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(echelon::mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

# Pure cores: standard library and Eigen only (tests/structure checks the includes).
add_subdirectory(simulator)
add_subdirectory(controllers)
add_subdirectory(formation)
add_subdirectory(experiment)
# Radio channels (ns-3) behind the formation network's channel interface.
add_subdirectory(channels)
# Reference models used to check the cores (MuJoCo).
add_subdirectory(validation)
# DDS types (generated) and the processes, adapters and command line.
add_subdirectory(idl)
add_subdirectory(services)

if(ECHELON_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ECHELON_BUILD_BENCH)
  add_subdirectory(bench)
endif()
