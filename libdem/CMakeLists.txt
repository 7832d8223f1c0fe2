add_library(dem
  contact/force_field.cpp
  integrate/velocity_verlet.cpp
  neighbor/neighbor_list.cpp
  neighbor/reach_refresh.cpp
  observe/observables.cpp
  prepare/preparation.cpp
  sim/simulation.cpp
  io/h5.cpp
  io/lammps_data.cpp
  io/run_file.cpp
  params/run_parameters.cpp
  sim/run_protocol.cpp
)
target_include_directories(dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX)
# sqrt never sets errno, so the pair kernel's lane-wise square roots become vector instructions.
target_compile_options(dem PRIVATE -fno-math-errno)
# OFF compiles no attraction code at all: the benchmark's reference for "a dry scene pays nothing
# for attraction".
option(DEM_ATTRACTION_KERNELS "Compile the pair kernels with attraction" ON)
target_compile_definitions(dem PRIVATE DEM_ATTRACTION_KERNELS=$<BOOL:${DEM_ATTRACTION_KERNELS}>)
target_include_directories(dem PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem PUBLIC ${HDF5_C_LIBRARIES})
target_compile_definitions(dem PUBLIC DEM_VERSION="${PROJECT_VERSION}" DEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
