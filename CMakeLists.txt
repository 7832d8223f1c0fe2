cmake_minimum_required(VERSION 3.20)
project(dem2d VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEM_NATIVE "Tune the kernels for the build host's vector width (-march=native)" ON)
option(DEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DEM_ENGINE "Build the simulation engine and dem-sim (OFF: the format, analysis and file tools only)" ON)

# Bit-for-bit agreement with LAMMPS and across thread counts needs IEEE arithmetic as written:
# no fast-math, no FMA contraction.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# The engine's tuning, for what links it (the format and the analysis are built without it).
add_library(dem_native INTERFACE)
if(DEM_NATIVE)
  target_compile_options(dem_native INTERFACE -march=native)
else()
  # The kernel's 8-lane vectors are split into SSE2 registers; GCC notes that passing them by value
  # would differ from an AVX-512 ABI, which does not matter for these inline functions.
  target_compile_options(dem_native INTERFACE -Wno-psabi)
endif()

if(DEM_ENGINE)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(libdem)
add_subdirectory(libanalysis)
add_subdirectory(tools)
if(DEM_ENGINE)
  add_subdirectory(bench)
endif()

if(DEM_BUILD_TESTS AND DEM_ENGINE)
  enable_testing()
  add_subdirectory(tests)
endif()
