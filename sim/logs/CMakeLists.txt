# SPDX-License-Identifier: Apache-2.0
add_library(driftlab_logs STATIC
  log_text.cpp
  odometry_log.cpp
  truth_log.cpp
  sonar_log.cpp
  log_replay.cpp
  odometry_fit.cpp
  calibration_pairs.cpp
  square_stops.cpp
)
target_link_libraries(driftlab_logs PUBLIC driftlab_session)
