add_executable(dem-bench-accuracy accuracy/accuracy.cpp)
target_link_libraries(dem-bench-accuracy PRIVATE dem)
