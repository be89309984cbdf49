cmake_minimum_required(VERSION 3.25)
# C is enabled because FindHDF5 (C component) needs it.
project(shockdem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHOCKDEM_BUILD_TESTS "Build the Catch2 unit tests" ON)
# The serial build is the default and needs no MPI; -DSHOCKDEM_MPI=ON builds the MPI one (scripts/dev.sh mpi).
option(SHOCKDEM_MPI "Spread sweeps (hugoniot, ramp, poly, converge) over MPI ranks: Debian's OpenMPI (docs/mpi.md)" OFF)

# Every dependency is a Debian package found through its own config file or CMake's module.
find_package(SUNDIALS 6 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(GSL REQUIRED)
find_package(Threads REQUIRED)  # --jobs: hugoniot, converge, poly, verify (core/task_pool)
find_package(OpenMP REQUIRED)  # the mechanics' (and coupling's) loops; --threads
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED CONFIG)
find_package(CLI11 2 REQUIRED CONFIG)
find_package(fmt 9 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(cereal 1.3 REQUIRED CONFIG)  # results carried between MPI ranks (run/result_archive.hpp)
if(SHOCKDEM_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# One warnings target every shockdem target links to.
add_library(shockdem_warnings INTERFACE)
target_compile_options(shockdem_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_subdirectory(src)
add_subdirectory(verification)

if(SHOCKDEM_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  include(CTest)
  include(Catch)
  add_subdirectory(tests)
endif()
