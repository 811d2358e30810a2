# SPDX-License-Identifier: Apache-2.0
add_library(driftlab_run STATIC
  scenario.cpp
  resident_memory.cpp
  scenario_runner.cpp
  run_log.cpp
  umbmark_runner.cpp
  odometry_calibration.cpp
  run_cost.cpp
)
target_link_libraries(driftlab_run PUBLIC driftlab_physics driftlab_render driftlab_session)
