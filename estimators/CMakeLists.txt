# SPDX-License-Identifier: Apache-2.0
# The estimators must build without Bullet, urdfdom or yaml-cpp, so that they
# can run on a real robot's logs: Eigen is their only dependency, and
# Boost.Math's headers at build time (statistics.cpp; not in the installed
# headers, so a plugin does not need them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)

add_library(driftlab_estimators STATIC
  pose2.cpp
  frame_change.cpp
  artifact.cpp
  local_perceptual_space.cpp
  map2d.cpp
  occupancy_grid.cpp
  map_ray_caster.cpp
  sonar_model.cpp
  laser_beam_model.cpp
  likelihood_field.cpp
  laser_likelihood.cpp
  sonar_beam.cpp
  free_space.cpp
  sonar_cone_table.cpp
  sonar_likelihood_row.cpp
  trajectory.cpp
  diff_drive_geometry.cpp
  wheel_odometry.cpp
  odometry_driven_estimator.cpp
  consistency_monitor.cpp
  dead_reckoning.cpp
  odometry_error_model.cpp
  statistics.cpp
  sample_summary.cpp
  mean_difference.cpp
  calibration.cpp
  error_model_fit.cpp
  umbmark.cpp
  gaussian_pose.cpp
  sample_clusters.cpp
  sample_set.cpp
  inverse_cdf_table.cpp
  sampled_pose.cpp
  sonar_weigher.cpp
  laser_weigher.cpp
  monte_carlo_localization.cpp
  trajectory_metrics.cpp
  parallel_blocks.cpp
  random_stream.cpp
)
# Installed with its headers under include/driftlab/estimators/, and linked
# into plugins (shared libraries): position-independent.
target_include_directories(driftlab_estimators SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_include_directories(driftlab_estimators PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/driftlab>)
set_target_properties(driftlab_estimators PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME estimators)
find_package(Threads REQUIRED)
target_link_libraries(driftlab_estimators PUBLIC Eigen3::Eigen Threads::Threads)

# What an estimator plugin links: the estimators, built position-independent,
# with the plugin interface (estimators/estimator_plugin.h).
add_library(driftlab_plugin INTERFACE)
target_link_libraries(driftlab_plugin INTERFACE driftlab_estimators)
set_target_properties(driftlab_plugin PROPERTIES EXPORT_NAME plugin INTERFACE_POSITION_INDEPENDENT_CODE ON)
