add_executable(dem-bench-accuracy accuracy/accuracy.cpp)
target_link_libraries(dem-bench-accuracy PRIVATE dem)

add_executable(dem-bench-kernel kernel/kernel_bench.cpp)
target_link_libraries(dem-bench-kernel PRIVATE dem)
