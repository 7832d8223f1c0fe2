# Offline analysis of stored run files: links the format alone, never the engine.
add_library(dem_analysis export/frame_table.cpp stats/block_average.cpp
                         stats/window_statistics.cpp frame_pass.cpp dist/particle_distributions.cpp)
target_link_libraries(dem_analysis PUBLIC dem_format)
