find_package(GTest REQUIRED)
include(GoogleTest)

# The GoogleTest suites in two layers, each suite named by its layer:
#   Unit*         tests/unit: no files, no prepared packings, milliseconds each;
#   Integration*  tests/integration: long runs, prepared packings, run files, or more than ~50 ms.
# `ctest -L unit`, `-L integration` and `-L system` (the script tests below) select a layer.
# ctest -j2 runs two test processes at once on two cores: one OpenMP thread each (tests that
# compare thread counts set them explicitly), and no spinning at barriers. gtest_discover_tests
# splits a list-valued property into its items, so its tests get the two variables as two
# one-item properties.
set(DEM_TEST_ENV "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
set(dem_gtest_env ENVIRONMENT OMP_NUM_THREADS=1 ENVIRONMENT_MODIFICATION OMP_WAIT_POLICY=set:PASSIVE)
foreach(layer unit integration)
  file(GLOB ${layer}_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  add_executable(dem-${layer}-tests ${${layer}_sources})
  target_include_directories(dem-${layer}-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dem-${layer}-tests PRIVATE dem_protocol dem_analysis GTest::gtest
                                                      GTest::gtest_main)
  target_compile_definitions(dem-${layer}-tests PRIVATE
    DEM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DEM_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
  # The label follows the suite's name, wherever its file lives (tests/integration/
  # skin_policy_test.cpp holds unit suites beside its integration one).
  gtest_discover_tests(dem-${layer}-tests TEST_FILTER "Unit*" DISCOVERY_TIMEOUT 60
                       PROPERTIES ${dem_gtest_env} LABELS unit)
  gtest_discover_tests(dem-${layer}-tests TEST_FILTER "Integration*" DISCOVERY_TIMEOUT 60
                       PROPERTIES ${dem_gtest_env} LABELS integration)
  # A suite named by neither layer would be discovered by neither call above, and never run:
  # listed (a line "Suite."), it fails this test.
  add_test(NAME ${layer}_suites_are_named_by_layer
           COMMAND dem-${layer}-tests --gtest_list_tests "--gtest_filter=-Unit*:Integration*")
  set_tests_properties(${layer}_suites_are_named_by_layer PROPERTIES
                       FAIL_REGULAR_EXPRESSION "\n[A-Za-z_][A-Za-z0-9_]*\\.\n" LABELS unit)
endforeach()
# dem-render's drawing (tools/dem-render: colour maps, images, layout) for its unit suites.
target_link_libraries(dem-unit-tests PRIVATE dem_render)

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
add_test(NAME threads_and_values
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness/check_threads_and_values.py
                 ${PROJECT_BINARY_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/threads-and-values)
add_test(NAME signals_at_every_phase
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness/check_signals.py
                 ${PROJECT_BINARY_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/signals)
add_test(NAME dem_stats
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_stats.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-stats)
add_test(NAME dem_dist
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_dist.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-dist)
add_test(NAME dem_profile
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_profile.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-profile)
add_test(NAME dem_corr
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_corr.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-corr)
add_test(NAME dem_collect
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_collect.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-collect)
add_test(NAME dem_render
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_render.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/dem-render)
add_test(NAME readme_first_command
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_readme_command.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/readme-first-command)
# The README's scene runs two threads: alone, not beside another test on a 2-core machine.
set_tests_properties(readme_first_command PROPERTIES RUN_SERIAL TRUE)
add_test(NAME shear_start
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_shear_start.py ${PROJECT_BINARY_DIR}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/shear-start)
# The sweep workflow (workflow/Snakefile): the small sweep end to end with -j 2, so alone; its
# Slurm part (a one-node cluster on localhost) is its own test, skipped where it cannot start.
add_test(NAME sweep_workflow
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/check_sweep.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/sweep-workflow)
set_tests_properties(sweep_workflow PROPERTIES RUN_SERIAL TRUE)
add_test(NAME sweep_slurm
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/check_sweep_slurm.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/sweep-slurm)
set_tests_properties(sweep_slurm PROPERTIES RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
# The validation rule's table (workflow/scripts/validation.py) on made-up products: no build.
add_test(NAME validation_table
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/check_validation_table.py
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/validation-table)
set_tests_properties(validation_table PROPERTIES LABELS integration)
add_test(NAME source_format
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.py ${PROJECT_SOURCE_DIR})

get_property(dem_script_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${dem_script_tests} PROPERTIES ENVIRONMENT "${DEM_TEST_ENV}")
add_test(NAME portable_build_matches_native
         COMMAND ${DEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/portable/check_portable.py ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR} --workdir ${CMAKE_CURRENT_BINARY_DIR}/portable-build)

# The script tests drive the built tools as a user does: the system layer.
set(dem_system_tests lammps_crosscheck cli_checks restart_and_crash_safety reader_mutation_fuzz
    interop_h5py_mdanalysis portable_build_matches_native parameter_table json_outputs
    layers_and_format_alone threads_and_values signals_at_every_phase dem_stats dem_dist
    readme_first_command shear_start
    dem_profile dem_corr dem_collect dem_render sweep_workflow sweep_slurm)
if(TEST schema_conformance)
  list(APPEND dem_system_tests schema_conformance)
endif()
set_tests_properties(${dem_system_tests} PROPERTIES LABELS system)
set_tests_properties(source_format PROPERTIES LABELS style)
