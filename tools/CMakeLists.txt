add_executable(dem-sim dem-sim/main.cpp dem-sim/progress.cpp)
target_link_libraries(dem-sim PRIVATE dem Boost::program_options)
add_executable(dem-export dem-export/main.cpp)
target_link_libraries(dem-export PRIVATE dem analysis Boost::program_options)
