# Offline analysis of stored run files: links the format alone, never the engine.
# FFTW (Debian libfftw3-dev) for the spatial correlations of corr/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(dem_analysis export/frame_table.cpp export/lammps_dump.cpp stats/block_average.cpp
                         stats/window_statistics.cpp stats/frame_observables.cpp frame_pass.cpp
                         dist/particle_distributions.cpp dist/contact_distributions.cpp
                         corr/grid_correlation.cpp corr/network_correlation.cpp
                         corr/spatial_correlation.cpp)
target_link_libraries(dem_analysis PUBLIC dem_format PRIVATE PkgConfig::FFTW3)
# Eigen (Debian libeigen3-dev) for the 2x2 stress tensors inside profile/ (private: no Eigen type
# crosses a header, so code built with other vectorisation flags never shares one).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_sources(dem_analysis PRIVATE profile/coarse_grain.cpp profile/shear_profile.cpp)
target_link_libraries(dem_analysis PRIVATE Eigen3::Eigen)
