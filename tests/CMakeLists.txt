find_package(GTest REQUIRED)

file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(dem-unit-tests ${unit_sources})
target_link_libraries(dem-unit-tests PRIVATE dem_protocol dem_analysis GTest::gtest GTest::gtest_main)
target_compile_definitions(dem-unit-tests PRIVATE
  DEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DEM_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
include(GoogleTest)
# ctest -j2 runs two test processes at once on two cores: one OpenMP thread each (tests that
# compare thread counts set them explicitly), and no spinning at barriers.
set(DEM_TEST_ENV "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
gtest_discover_tests(dem-unit-tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${DEM_TEST_ENV}")

# Interoperability and cross-checks that drive the installed tools (system Python: numpy, h5py).
set(DEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with numpy and h5py (Debian packages)")
add_test(NAME lammps_crosscheck
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/crosscheck.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/lammps-crosscheck)
add_test(NAME cli_checks
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cli.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/cli-checks)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py)
  add_test(NAME schema_conformance
           COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py ${PROJECT_BINARY_DIR}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/schema-check)
endif()
add_test(NAME restart_and_crash_safety
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/restart/check_restart.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/restart-checks)
add_test(NAME reader_mutation_fuzz
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/mutate_reader.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/reader-fuzz)
add_test(NAME interop_h5py_mdanalysis
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interop/check_mdanalysis.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/interop)
add_test(NAME parameter_table
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_parameters.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/parameter-table)
add_test(NAME json_outputs
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_json.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/json-outputs)
add_test(NAME layers_and_format_alone
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layers.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/layers)
add_test(NAME source_format
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.py ${PROJECT_SOURCE_DIR})

get_property(dem_script_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${dem_script_tests} PROPERTIES ENVIRONMENT "${DEM_TEST_ENV}")
add_test(NAME portable_build_matches_native
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/portable/check_portable.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/portable-build)
