# The time stepper: SIMD pair kernels, neighbour lists, velocity Verlet, measurement, OpenMP teams.
add_library(dem_engine
  contact/contact_time.cpp
  contact/force_field.cpp
  integrate/velocity_verlet.cpp
  neighbor/neighbor_list.cpp
  neighbor/reach_refresh.cpp
  observe/measure.cpp
  sim/simulation.cpp
)
target_link_libraries(dem_engine PUBLIC dem_core dem_native OpenMP::OpenMP_CXX)
# sqrt never sets errno, so the pair kernel's lane-wise square roots become vector instructions.
target_compile_options(dem_engine PRIVATE -fno-math-errno)
# OFF compiles no attraction code at all: the benchmark's reference for "a dry scene pays nothing
# for attraction".
option(DEM_ATTRACTION_KERNELS "Compile the pair kernels with attraction" ON)
target_compile_definitions(dem_engine PRIVATE
                           DEM_ATTRACTION_KERNELS=$<BOOL:${DEM_ATTRACTION_KERNELS}>)
