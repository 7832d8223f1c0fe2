add_executable(dem-bench-accuracy accuracy/accuracy.cpp)
target_link_libraries(dem-bench-accuracy PRIVATE dem_protocol)

add_executable(dem-bench-kernel kernel/kernel_bench.cpp)
target_link_libraries(dem-bench-kernel PRIVATE dem_engine dem_format)

add_executable(dem-bench-machine machine/machine_probe.cpp)
target_compile_options(dem-bench-machine PRIVATE -fno-math-errno)
find_package(Threads REQUIRED)
target_link_libraries(dem-bench-machine PRIVATE dem_native Threads::Threads)

# The analysis tools' floor: RunFileReader::frame(k) for every frame, nothing else
# (bench/analysis/tool_speed.py).
add_executable(dem-bench-read-frames analysis/read_frames.cpp)
target_link_libraries(dem-bench-read-frames PRIVATE dem_format)
