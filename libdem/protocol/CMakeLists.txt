# Runs: preparation, the shear protocol, restart, verification by replay.
add_library(dem_protocol preparation.cpp state_exchange.cpp provenance.cpp shear_loop.cpp run_start.cpp
                         fresh_run.cpp restart_run.cpp verify_run.cpp)
target_link_libraries(dem_protocol PUBLIC dem_engine dem_format)
