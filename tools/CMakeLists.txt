# The dem-* programs, each a thin shell on the shared front end (common/tool.hpp).
add_library(dem_tool STATIC common/tool.cpp)
target_include_directories(dem_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_tool PUBLIC dem_core Boost::program_options nlohmann_json::nlohmann_json)

# What the analysis tools share: their options and the opening of a run file.
add_library(dem_run_file_tool STATIC common/run_file_tool.cpp)
target_link_libraries(dem_run_file_tool PUBLIC dem_tool dem_format)

# File tools: the format and the analysis alone.
add_executable(dem-export dem-export/main.cpp)
target_link_libraries(dem-export PRIVATE dem_tool dem_analysis)
add_executable(dem-stats dem-stats/main.cpp)
target_link_libraries(dem-stats PRIVATE dem_run_file_tool dem_analysis)
add_executable(dem-dist dem-dist/main.cpp)
target_link_libraries(dem-dist PRIVATE dem_run_file_tool dem_analysis)
add_executable(dem-profile dem-profile/main.cpp)
target_link_libraries(dem-profile PRIVATE dem_run_file_tool dem_analysis)
add_executable(dem-corr dem-corr/main.cpp)
target_link_libraries(dem-corr PRIVATE dem_run_file_tool dem_analysis)
add_executable(dem-collect dem-collect/main.cpp)
target_link_libraries(dem-collect PRIVATE dem_run_file_tool dem_analysis)
add_executable(dem-log dem-log/main.cpp)
target_link_libraries(dem-log PRIVATE dem_tool dem_format)

if(DEM_ENGINE)
  add_executable(dem-sim dem-sim/main.cpp dem-sim/progress.cpp)
  target_link_libraries(dem-sim PRIVATE dem_tool dem_protocol dem_analysis)
endif()

# Snapshots: the drawing (colour maps, images, layout; cairo) as a library the unit tests link,
# and the program.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(dem_render STATIC dem-render/colormap.cpp dem-render/render.cpp)
target_include_directories(dem_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem_render PUBLIC dem_format PkgConfig::CAIRO)
add_executable(dem-render dem-render/main.cpp)
target_link_libraries(dem-render PRIVATE dem_run_file_tool dem_render)
