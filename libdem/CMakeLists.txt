add_library(dem
  engine/contact/force_field.cpp
  engine/integrate/velocity_verlet.cpp
  engine/neighbor/neighbor_list.cpp
  engine/neighbor/reach_refresh.cpp
  engine/observe/observables.cpp
  protocol/preparation.cpp
  engine/sim/simulation.cpp
  format/h5.cpp
  format/lammps_data.cpp
  format/run_file.cpp
  core/run_parameters.cpp
  protocol/run_protocol.cpp
)
target_include_directories(dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX)
target_compile_options(dem PRIVATE -fno-math-errno)
option(DEM_ATTRACTION_KERNELS "Compile the pair kernels with attraction" ON)
target_compile_definitions(dem PRIVATE DEM_ATTRACTION_KERNELS=$<BOOL:${DEM_ATTRACTION_KERNELS}>)
target_include_directories(dem PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(dem PUBLIC ${HDF5_C_LIBRARIES})
target_compile_definitions(dem PUBLIC DEM_VERSION="${PROJECT_VERSION}" DEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
