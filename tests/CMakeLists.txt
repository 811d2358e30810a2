# SPDX-License-Identifier: Apache-2.0
find_package(GTest REQUIRED)
include(GoogleTest)

# The sanitized build optimizes the libraries at -O1 (see the top level); the
# tests' own code builds three times faster at -O0 and runs little of the time.
# The Release build's tests build at -O1: a third less compile than -O3, in
# code whose time is the libraries' (which stay at -O3).
if(DRIFTLAB_SANITIZE)
  add_compile_options(-O0)
else()
  add_compile_options(-O1)
endif()

# One test binary per module, linking only the layer it tests (and what that
# layer links): driftlab_test(NAME LINKS library... SOURCES file...).
# DRIFTLAB_SOURCE_DIR lets tests find robots/, worlds/ and scenarios/,
# DRIFTLAB_EXE the command line (a test that runs it depends on it too).
# The headers every test includes (gtest, Eigen, the standard library's)
# parse once, into a header precompiled for all the test binaries: they were
# a third of each test file's compile, twice over in CI (the build and the
# sanitized build). Nothing of a layer above the estimators goes in it, so a
# test sees only what its own layer includes. Built with the tests' flags.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_headers.cpp "// the precompiled test headers' own unit\n")
add_library(driftlab_test_headers OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_headers.cpp)
target_link_libraries(driftlab_test_headers PRIVATE GTest::gtest driftlab_estimators)  # for Eigen's headers
target_precompile_headers(driftlab_test_headers PRIVATE
  <gtest/gtest.h> <Eigen/Core> <Eigen/Dense>
  <algorithm> <cmath> <filesystem> <fstream> <functional> <map> <memory> <optional> <sstream> <string> <vector>)

function(driftlab_test name)
  cmake_parse_arguments(PARSE_ARGV 1 test "" "" "LINKS;SOURCES")
  if(NOT test_LINKS OR NOT test_SOURCES)
    message(FATAL_ERROR "driftlab_test(${name}): give LINKS (the layer it tests) and SOURCES")
  endif()
  add_executable(${name} ${test_SOURCES})
  target_link_libraries(${name} PRIVATE ${test_LINKS} GTest::gtest_main)
  target_precompile_headers(${name} REUSE_FROM driftlab_test_headers)
  target_compile_definitions(${name} PRIVATE
    DRIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DRIFTLAB_EXE="$<TARGET_FILE:driftlab>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1"
               FIXTURES_REQUIRED test_processes)
  set_property(GLOBAL APPEND PROPERTY DRIFTLAB_GTEST_LISTS ${name}_TESTS)
endfunction()

# After every test that may start processes: none of this build's programs still runs.
add_test(NAME NoProcessOutlivesTheTests COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_process_outlives.sh ${PROJECT_BINARY_DIR})
set_tests_properties(NoProcessOutlivesTheTests PROPERTIES FIXTURES_CLEANUP test_processes TIMEOUT 30)

driftlab_test(estimators_test LINKS driftlab_estimators SOURCES
  pose2_test.cpp
  dead_reckoning_test.cpp
  trajectory_metrics_test.cpp
  trajectory_alignment_test.cpp
  random_stream_test.cpp
  fast_exp_test.cpp
  statistics_test.cpp
  sample_summary_test.cpp
  calibration_test.cpp
  gaussian_pose_test.cpp
  sample_set_test.cpp
  inverse_cdf_table_test.cpp
  sampled_pose_test.cpp
  frame_change_test.cpp
  local_perceptual_space_test.cpp
  sonar_model_test.cpp
  error_model_bootstrap_test.cpp
  augmented_gaussian_pose_test.cpp)

driftlab_test(physics_test LINKS driftlab_physics SOURCES physics_test.cpp)
driftlab_test(robot_description_test LINKS driftlab_model SOURCES robot_description_test.cpp)
driftlab_test(wheel_encoders_test LINKS driftlab_physics SOURCES wheel_encoders_test.cpp)
driftlab_test(drive_controller_test LINKS driftlab_physics SOURCES drive_controller_test.cpp)
driftlab_test(config_errors_test LINKS driftlab_run SOURCES config_errors_test.cpp nearest_name_test.cpp shipped_data_test.cpp)
add_dependencies(config_errors_test driftlab)
driftlab_test(scenario_test LINKS driftlab_run driftlab_logs SOURCES scenario_test.cpp reference_defaults_test.cpp)
add_dependencies(scenario_test driftlab)
driftlab_test(consistency_test LINKS driftlab_run SOURCES consistency_test.cpp)
driftlab_test(world_artifacts_test LINKS driftlab_physics SOURCES world_artifacts_test.cpp)
driftlab_test(occupancy_grid_test LINKS driftlab_physics SOURCES occupancy_grid_test.cpp)
driftlab_test(laser_test LINKS driftlab_physics SOURCES laser_test.cpp)
add_dependencies(occupancy_grid_test driftlab)
driftlab_test(sweep_test LINKS driftlab_sweep SOURCES sweep_test.cpp compare_margins_test.cpp)
driftlab_test(odometry_fit_test LINKS driftlab_logs SOURCES odometry_fit_real_log_test.cpp)
add_dependencies(odometry_fit_test driftlab)
driftlab_test(bag_log_test LINKS driftlab_logs SOURCES bag_log_test.cpp mcap_test.cpp)
target_link_libraries(bag_log_test PRIVATE driftlab_bag_libraries)
add_dependencies(bag_log_test driftlab)
driftlab_test(ros1_bag_file_test LINKS driftlab_logs SOURCES ros1_bag_file_test.cpp serialized_messages_test.cpp)
target_link_libraries(ros1_bag_file_test PRIVATE driftlab_bag_libraries)

# The layers' dependency rule (the README's layout): includes, include
# cycles and what each layer's library links.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME LayerDependencies
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/layer_dependencies.py ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/layer_links.txt)
# The replay path without the simulator: linked against the log layer alone,
# and (ldd) loading neither Bullet nor OSMesa.
add_executable(replay_without_simulator_test replay_without_simulator_test.cpp)
target_link_libraries(replay_without_simulator_test PRIVATE driftlab_logs GTest::gtest_main)
target_compile_definitions(replay_without_simulator_test PRIVATE DRIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(replay_without_simulator_test DISCOVERY_TIMEOUT 60 TEST_LIST replay_without_simulator_test_TESTS
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1")
set_property(GLOBAL APPEND PROPERTY DRIFTLAB_GTEST_LISTS replay_without_simulator_test_TESTS)
add_test(NAME ReplayLoadsNeitherBulletNorOSMesa
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/loads_no_simulator_libraries.sh $<TARGET_FILE:replay_without_simulator_test>)
add_test(NAME OsmesaIsLoadedByTheFirstSnapshot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/loads_osmesa_on_first_use.sh $<TARGET_FILE:driftlab>)
add_test(NAME SameHashOnEveryVectorPath
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/same_hash_on_every_vector_path.sh $<TARGET_FILE:driftlab>)
driftlab_test(snapshot_test LINKS driftlab_render SOURCES snapshot_test.cpp)
driftlab_test(map_ray_caster_test LINKS driftlab_model SOURCES map_ray_caster_test.cpp)
driftlab_test(sonar_ring_test LINKS driftlab_physics SOURCES sonar_ring_test.cpp)
driftlab_test(localization_test LINKS driftlab_model SOURCES localization_test.cpp)
# Every case here is `long` (tests/test_labels.cmake.in), which the sanitized suite leaves out: not built there.
if(NOT DRIFTLAB_SANITIZE)
  driftlab_test(localization_scenarios_test LINKS driftlab_sweep SOURCES localization_scenarios_test.cpp)
  add_dependencies(localization_scenarios_test driftlab)
endif()
driftlab_test(sweep_command_test LINKS driftlab_config SOURCES sweep_command_test.cpp)
add_dependencies(sweep_command_test driftlab)

# The Slurm path on a one-node cluster started for the test (skipped, with
# the reason, where the machine cannot host one). Each test's cluster lives
# under build/slurm-tests/; the cleanup fixture stops whatever a killed test
# left there, and fails if any of it still runs.
set(slurm_work ${PROJECT_BINARY_DIR}/slurm-tests)
add_test(NAME SlurmSweepOnALocalCluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:driftlab> ${PROJECT_SOURCE_DIR}
                 ${slurm_work}/sweep)
add_test(NAME SlurmClusterOfAKilledTestIsCleanedUp
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_killed_test.sh ${PROJECT_SOURCE_DIR} ${slurm_work}/killed)
add_test(NAME SlurmTestsCleanup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cleanup.sh ${PROJECT_SOURCE_DIR} ${slurm_work})
set_tests_properties(SlurmSweepOnALocalCluster SlurmClusterOfAKilledTestIsCleanedUp PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED "slurm_cluster;test_processes"
                     RESOURCE_LOCK slurm_cluster)
set_tests_properties(SlurmTestsCleanup PROPERTIES FIXTURES_CLEANUP slurm_cluster TIMEOUT 60)
driftlab_test(run_folder_test LINKS driftlab_sweep SOURCES run_folder_test.cpp json_text_test.cpp)
add_dependencies(run_folder_test driftlab)
driftlab_test(output_folders_test LINKS driftlab_config SOURCES output_folders_test.cpp)
add_dependencies(output_folders_test driftlab)
driftlab_test(run_cost_test LINKS driftlab_run SOURCES run_cost_test.cpp)
add_dependencies(run_cost_test driftlab)
driftlab_test(command_line_errors_test LINKS driftlab_config SOURCES command_line_errors_test.cpp)
add_dependencies(command_line_errors_test driftlab)
driftlab_test(survival_test LINKS driftlab_run SOURCES survival_test.cpp)
add_dependencies(survival_test driftlab)
driftlab_test(log_replay_test LINKS driftlab_logs SOURCES log_replay_test.cpp)
add_dependencies(log_replay_test driftlab)
driftlab_test(score_command_test LINKS driftlab_logs driftlab_sweep SOURCES score_command_test.cpp time_offset_test.cpp score_sweep_test.cpp)
target_link_libraries(score_command_test PRIVATE driftlab_bag_libraries)
add_dependencies(score_command_test driftlab)
driftlab_test(odometry_calibration_log_test LINKS driftlab_run driftlab_logs SOURCES odometry_calibration_log_test.cpp)
add_dependencies(odometry_calibration_log_test driftlab)

# The loaders' fuzz targets, and their kept corpora run as regression tests.
add_subdirectory(fuzz)

# Estimators driftlab did not build: plugins of its own making for the tests
# (one that misbehaves on purpose, one of another interface version, one that
# is no plugin at all), and pipe-protocol clients that go wrong (pipe_clients/).
add_library(driftlab_test_plugin MODULE plugins/test_estimators_plugin.cpp)
add_library(driftlab_wrong_interface_plugin MODULE plugins/wrong_interface_plugin.cpp)
add_library(driftlab_no_entry_plugin MODULE plugins/no_entry_plugin.cpp)
add_library(driftlab_exit_on_load_plugin MODULE plugins/exit_on_load_plugin.cpp)
foreach(plugin driftlab_test_plugin driftlab_wrong_interface_plugin driftlab_no_entry_plugin driftlab_exit_on_load_plugin)
  target_link_libraries(${plugin} PRIVATE driftlab_plugin)
endforeach()
driftlab_test(external_estimators_test LINKS driftlab_run driftlab_logs SOURCES external_estimators_test.cpp)
add_dependencies(external_estimators_test driftlab driftlab_test_plugin driftlab_wrong_interface_plugin
                 driftlab_no_entry_plugin driftlab_exit_on_load_plugin driftlab_gaussian_plugin)
target_compile_definitions(external_estimators_test PRIVATE
  DRIFTLAB_TEST_PLUGIN="$<TARGET_FILE:driftlab_test_plugin>"
  DRIFTLAB_WRONG_INTERFACE_PLUGIN="$<TARGET_FILE:driftlab_wrong_interface_plugin>"
  DRIFTLAB_NO_ENTRY_PLUGIN="$<TARGET_FILE:driftlab_no_entry_plugin>"
  DRIFTLAB_EXIT_ON_LOAD_PLUGIN="$<TARGET_FILE:driftlab_exit_on_load_plugin>"
  DRIFTLAB_GAUSSIAN_PLUGIN="$<TARGET_FILE:driftlab_gaussian_plugin>")
# The Python client module of the pipe protocol, on its own.
add_test(NAME PythonClientModule
         COMMAND Python3::Interpreter -m unittest -v driftlab_estimator_test
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(PythonClientModule PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools")
# The Python module `driftlab` (tools/python/), by Debian's python3 with the
# build's module first on its path: each test function of tests/python/ a
# test of its own (so ctest spreads them over the cores), then the examples
# that use it (examples/python_pytest/), as a user runs them.
if(DRIFTLAB_BUILD_PYTHON)
  find_program(DRIFTLAB_MODULE_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  set(python_test_environment "PYTHONPATH=${PROJECT_BINARY_DIR}/tools/python" "DRIFTLAB_EXE=$<TARGET_FILE:driftlab>"
      "DRIFTLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "MPLBACKEND=Agg" "PYTHONDONTWRITEBYTECODE=1")
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_driftlab_module.py python_tests REGEX "^def test_")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_driftlab_module.py)
  foreach(line ${python_tests})
    string(REGEX REPLACE "^def (test_[a-z0-9_]*).*" "\\1" python_test "${line}")
    add_test(NAME PythonModule.${python_test}
             COMMAND ${DRIFTLAB_MODULE_TEST_PYTHON} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python/test_driftlab_module.py -k ${python_test}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(PythonModule.${python_test} PROPERTIES ENVIRONMENT "${python_test_environment}" LABELS slow
                         TIMEOUT 600 FIXTURES_REQUIRED test_processes)
  endforeach()
  add_test(NAME PythonModuleExamples
           COMMAND ${DRIFTLAB_MODULE_TEST_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/examples/python_pytest
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(PythonModuleExamples PROPERTIES ENVIRONMENT "${python_test_environment}" LABELS scenario
                       TIMEOUT 900 FIXTURES_REQUIRED test_processes)
endif()
# The SDK as a user meets it: installed into a fresh prefix, the C++ plugin
# example built against the installed package alone, both examples' scenarios
# and sweep gates.
add_test(NAME SdkExamplesBuildAgainstTheInstalledPackage
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_examples_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/sdk-examples)
set_tests_properties(SdkExamplesBuildAgainstTheInstalledPackage PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED test_processes)
# The Debian packages (cmake/debian_packages.cmake) built from this tree, checked, unpacked
# into an empty root and run from there; the CI kit (examples/ci/) against them.
add_test(NAME DebianPackagesWorkFromAnEmptyRoot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/debian_packages_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/debian-packages-test)
set_tests_properties(DebianPackagesWorkFromAnEmptyRoot PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED test_processes)
# The JSON outputs against their published schemas (docs/schema/), and the JUnit file.
add_test(NAME JsonOutputsMatchTheirSchemas
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/json_schema_test.py $<TARGET_FILE:driftlab>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/json-schema-test)
set_tests_properties(JsonOutputsMatchTheirSchemas PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED test_processes
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# --quiet, --json, -j and the CPU affinity, the bash completion, plot beside the executable.
add_test(NAME CommandLineConventions
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_conventions_test.py $<TARGET_FILE:driftlab>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/cli-conventions-test)
set_tests_properties(CommandLineConventions PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED test_processes
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# driftlab's bags in ROS's own Python bag library, and that library's bags replayed.
add_test(NAME BagsAndRosPython
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/bag_tools_test.py $<TARGET_FILE:driftlab> ${PROJECT_SOURCE_DIR})
set_tests_properties(BagsAndRosPython PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED test_processes
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

# The progress bar is the command line's own (tools/), built into its test.
driftlab_test(progress_bar_test LINKS driftlab_sweep SOURCES progress_bar_test.cpp ${PROJECT_SOURCE_DIR}/tools/progress_bar.cpp
              read_progress_line_test.cpp ${PROJECT_SOURCE_DIR}/tools/read_progress_line.cpp)
target_link_libraries(progress_bar_test PRIVATE driftlab_logs)

# Labels (`ctest -L quick`, -L slow, -L statistical, -L scenario, -L long,
# -L sanitizer): the GoogleTest cases by their suite, once CTest has
# discovered them (test_labels.cmake.in), the others here; every test has
# one (EveryTestHasALabel).
get_property(DRIFTLAB_GTEST_LISTS GLOBAL PROPERTY DRIFTLAB_GTEST_LISTS)
string(REPLACE ";" " " DRIFTLAB_GTEST_LISTS "${DRIFTLAB_GTEST_LISTS}")
if(DRIFTLAB_SANITIZE)
  set(DRIFTLAB_SANITIZE TRUE)
else()
  set(DRIFTLAB_SANITIZE FALSE)
endif()
configure_file(test_labels.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/test_labels.cmake @ONLY)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/test_labels.cmake)
set(sanitizer_label "")
if(DRIFTLAB_SANITIZE)
  set(sanitizer_label sanitizer)
endif()
set_tests_properties(NoProcessOutlivesTheTests LayerDependencies ReplayLoadsNeitherBulletNorOSMesa OsmesaIsLoadedByTheFirstSnapshot PythonClientModule
                     JsonOutputsMatchTheirSchemas PROPERTIES LABELS "quick;${sanitizer_label}")
set_tests_properties(SlurmSweepOnALocalCluster SlurmClusterOfAKilledTestIsCleanedUp
                     SlurmTestsCleanup BagsAndRosPython PROPERTIES LABELS "scenario;${sanitizer_label}")
# Nine laser runs: the vector paths' bits are the unit tests' under the sanitizers.
set_tests_properties(SameHashOnEveryVectorPath PROPERTIES LABELS "scenario;long;${sanitizer_label}")
# The SDK's examples and the packages: a plugin built against an instrumented install would need the
# sanitizers' flags of its own, and nobody ships an instrumented package.
set_tests_properties(SdkExamplesBuildAgainstTheInstalledPackage DebianPackagesWorkFromAnEmptyRoot
                     PROPERTIES LABELS "scenario;long;${sanitizer_label}")
set_tests_properties(CommandLineConventions PROPERTIES LABELS "slow;${sanitizer_label}")
# The figures the docs quote against what driftlab computes now (docs/figures.yaml).
add_test(NAME DocsFiguresAreCurrent
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/docs_figures.py $<TARGET_FILE:driftlab> --check)
set_tests_properties(DocsFiguresAreCurrent PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED test_processes
                     LABELS "scenario;long;${sanitizer_label}"
                     ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
# Every § and Eq the code and docs cite is explained in docs/model.md.
add_test(NAME NotesCitationsResolve COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/notes_citations_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(NotesCitationsResolve PROPERTIES LABELS "quick;${sanitizer_label}")
# No file points outside the repository; "seed" is a random seed, never the notes.
add_test(NAME RepositoryStandsAlone COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/stands_alone_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(RepositoryStandsAlone PROPERTIES LABELS "quick;${sanitizer_label}")
# Alignment and evo's APE and RPE against NumPy, on random trajectories.
add_executable(alignment_probe alignment_probe.cpp)
target_link_libraries(alignment_probe PRIVATE driftlab_estimators)
# Debian's python3, which has python3-numpy (tools/dev.sh installs it), before any other on the PATH.
find_program(DRIFTLAB_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DRIFTLAB_DEBIAN_PYTHON)
  set(DRIFTLAB_DEBIAN_PYTHON ${Python3_EXECUTABLE})
endif()
add_test(NAME AlignmentAgreesWithNumPy
         COMMAND ${DRIFTLAB_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/alignment_reference_test.py $<TARGET_FILE:alignment_probe>)
set_tests_properties(AlignmentAgreesWithNumPy PROPERTIES LABELS "quick;${sanitizer_label}")
# driftlab's MCAP as Foxglove's own readers see it (skipped, saying why, without Node or the npm packages).
add_test(NAME McapReadByFoxglovesReaders
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_independent_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(McapReadByFoxglovesReaders PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "slow;${sanitizer_label}")
# Every test carries one of the labels above: none is quick by default.
add_test(NAME EveryTestHasALabel
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/every_test_labelled.py ${PROJECT_BINARY_DIR})
set_tests_properties(EveryTestHasALabel PROPERTIES LABELS "quick;${sanitizer_label}")
# Functions over 80 lines say why (`// Long:`); tools/function_lengths.py lists them.
add_test(NAME LongFunctionsSayWhy
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/function_lengths.py ${PROJECT_SOURCE_DIR} --check)
set_tests_properties(LongFunctionsSayWhy PROPERTIES LABELS "quick;${sanitizer_label}")
