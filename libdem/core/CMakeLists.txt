# Plain data: particles, the sheared box, the parameters and their one table, observables.
add_library(dem_core run_parameters.cpp observables.cpp)
target_include_directories(dem_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dem_core PUBLIC Boost::program_options)
target_compile_definitions(dem_core PUBLIC DEM_VERSION="${PROJECT_VERSION}"
                                           DEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
