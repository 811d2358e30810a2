# SPDX-License-Identifier: Apache-2.0
# Fuzz targets of the loaders (tests/fuzz/README.md). Every target is built
# twice over: with libFuzzer when DRIFTLAB_FUZZ is on (clang only), and always
# as <target>_corpus, a plain executable the suite runs over the kept corpus
# and crash reproducers.
set(DRIFTLAB_FUZZ_TARGETS fuzz_scenario fuzz_world fuzz_robot fuzz_odometry_log fuzz_truth_log fuzz_sonar_log
    fuzz_calibration_pairs fuzz_square_stops fuzz_sweep_folder fuzz_run_metrics fuzz_scenario_overrides
    fuzz_command_line fuzz_bag fuzz_mcap fuzz_map_image fuzz_laser_log fuzz_trajectory_file)

add_library(driftlab_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(driftlab_fuzz_input PUBLIC driftlab_sim)
target_compile_definitions(driftlab_fuzz_input PUBLIC DRIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(target IN LISTS DRIFTLAB_FUZZ_TARGETS)
  add_executable(${target}_corpus ${target}.cpp replay_main.cpp)
  target_link_libraries(${target}_corpus PRIVATE driftlab_fuzz_input)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${target})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${target})
  endif()
  add_test(NAME FuzzCorpus.${target} COMMAND ${target}_corpus ${inputs})
  set_tests_properties(FuzzCorpus.${target} PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp;UBSAN_OPTIONS=print_stacktrace=1"
    LABELS "quick$<$<BOOL:${DRIFTLAB_SANITIZE}>:;sanitizer>")
  if(DRIFTLAB_FUZZ)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE driftlab_fuzz_input)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
