# SPDX-License-Identifier: Apache-2.0
find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)

# The commands, a library: the command line (driftlab.cpp, its table and
# main) and the Python module (python/) are two faces of it.
add_library(driftlab_commands STATIC completion.cpp man_page.cpp score_command.cpp score_inputs.cpp score_bounds.cpp score_junit.cpp score_sweep.cpp invocation.cpp output_file.cpp run_report.cpp log_commands.cpp map_command.cpp bench.cpp bag_bench.cpp external_bench.cpp fixed_cost_bench.cpp sweep_bench.cpp sweep_commands.cpp progress_bar.cpp read_progress_line.cpp command_output.cpp supervised_command.cpp)
target_link_libraries(driftlab_commands PUBLIC driftlab_sim Threads::Threads CLI11::CLI11)
driftlab_use_sim_headers(driftlab_commands)
add_executable(driftlab driftlab.cpp)
target_link_libraries(driftlab PRIVATE driftlab_commands)
driftlab_use_sim_headers(driftlab)
# `driftlab plot` runs plot_run.py from beside its executable: copied there in
# the build tree, installed to share/driftlab (sim/config/install_layout.h).
configure_file(plot_run.py ${CMAKE_CURRENT_BINARY_DIR}/plot_run.py COPYONLY)
install(FILES plot_run.py DESTINATION ${CMAKE_INSTALL_DATADIR}/driftlab COMPONENT cli)
# Bash completion, generated from the command table at every build.
add_custom_command(TARGET driftlab POST_BUILD
  COMMAND sh -c "\"$1\" completion bash > \"$2\"" sh $<TARGET_FILE:driftlab> ${CMAKE_CURRENT_BINARY_DIR}/driftlab.bash
  VERBATIM)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/driftlab.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME driftlab COMPONENT cli)
# The manual page, generated from the same table, gzipped as Debian's policy
# asks (-n: no time stamp, so the same build gives the same bytes).
add_custom_command(TARGET driftlab POST_BUILD
  COMMAND sh -c "\"$1\" manual | gzip -9n > \"$2\"" sh $<TARGET_FILE:driftlab> ${CMAKE_CURRENT_BINARY_DIR}/driftlab.1.gz
  VERBATIM)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/driftlab.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli)

# The built-in Gaussian pose as a plugin (installed to lib/driftlab/plugins/): the
# bench's measure of the plugin boundary, and a plugin to start from.
add_library(driftlab_gaussian_plugin MODULE plugins/gaussian_pose_plugin.cpp)
target_link_libraries(driftlab_gaussian_plugin PRIVATE driftlab_plugin)
set_target_properties(driftlab_gaussian_plugin PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
add_dependencies(driftlab driftlab_gaussian_plugin)
target_compile_definitions(driftlab_commands PRIVATE DRIFTLAB_GAUSSIAN_PLUGIN="$<TARGET_FILE:driftlab_gaussian_plugin>")

# The smallest C++ client of the pipe protocol: the bench's measure of its throughput.
add_executable(driftlab_pipe_null_client pipe_null_client.cpp)
add_dependencies(driftlab driftlab_pipe_null_client)
target_compile_definitions(driftlab_commands PRIVATE DRIFTLAB_PIPE_NULL_CLIENT="$<TARGET_FILE:driftlab_pipe_null_client>")

if(DRIFTLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
