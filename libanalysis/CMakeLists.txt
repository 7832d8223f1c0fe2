# Offline analysis of stored run files: links the format alone, never the engine.
# FFTW (Debian libfftw3-dev) for the spatial correlations of corr/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_library(dem_analysis export/frame_table.cpp stats/block_average.cpp
                         stats/window_statistics.cpp frame_pass.cpp dist/particle_distributions.cpp
                         corr/grid_correlation.cpp corr/network_correlation.cpp
                         corr/spatial_correlation.cpp)
target_link_libraries(dem_analysis PUBLIC dem_format PRIVATE PkgConfig::FFTW3)
