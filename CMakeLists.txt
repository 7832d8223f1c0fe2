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

# Bit-for-bit agreement with LAMMPS and across thread counts needs IEEE arithmetic as written:
# no fast-math, no FMA contraction.
add_compile_options(-Wall -Wextra -ffp-contract=off)
if(DEM_NATIVE)
  add_compile_options(-march=native)
else()
  # The kernel's 8-lane vectors are split into SSE2 registers; GCC notes that passing them by value
  # would differ from an AVX-512 ABI, which does not matter for these inline functions.
  add_compile_options(-Wno-psabi)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Boost REQUIRED COMPONENTS program_options)

add_subdirectory(libdem)
add_subdirectory(libanalysis)
add_subdirectory(tools)
add_subdirectory(bench)

if(DEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
