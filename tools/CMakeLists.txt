find_package(CLI11 REQUIRED CONFIG)
find_package(Threads REQUIRED)

add_executable(driftlab driftlab.cpp run_report.cpp log_commands.cpp bench.cpp sweep_bench.cpp sweep_commands.cpp progress_bar.cpp)
target_link_libraries(driftlab PRIVATE driftlab_sim Threads::Threads)
target_link_libraries(driftlab PRIVATE CLI11::CLI11)
# `driftlab plot` runs tools/plot_run.py from the source tree.
target_compile_definitions(driftlab PRIVATE DRIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
