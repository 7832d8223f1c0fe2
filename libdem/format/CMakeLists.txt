# The run-file format (schemas/run-file.md) and LAMMPS data files: HDF5, JSON and plain values.
add_library(dem_format h5.cpp json_text.cpp committed_file.cpp run_file_writer.cpp
                       run_file_reader.cpp lammps_data.cpp)
target_link_libraries(dem_format PUBLIC dem_core nlohmann_json::nlohmann_json ${HDF5_C_LIBRARIES})
target_include_directories(dem_format PUBLIC ${HDF5_INCLUDE_DIRS})
