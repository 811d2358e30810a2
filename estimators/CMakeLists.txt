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
  box_buckets.cpp
  obstacle_outline.cpp
  likelihood_field.cpp
  likelihood_field_batch.cpp
  scanner_poses.cpp
  simd_path.cpp
  laser_likelihood.cpp
  laser_field_moments.cpp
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
  error_model_bootstrap.cpp
  umbmark.cpp
  gaussian_pose.cpp
  augmented_gaussian_pose.cpp
  sample_clusters.cpp
  sample_set.cpp
  inverse_cdf_table.cpp
  sampled_pose.cpp
  sonar_weigher.cpp
  laser_weigher.cpp
  monte_carlo_localization.cpp
  trajectory_metrics.cpp
  trajectory_alignment.cpp
  trajectory_association.cpp
  ape_rpe.cpp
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
# Eigen and the standard library, parsed once for every file here (not the
# installed SDK's concern: a plugin builds as its author's build says).
target_precompile_headers(driftlab_estimators PRIVATE <Eigen/Core> <Eigen/Dense> <algorithm> <cmath> <string> <vector>)

# A user's code that includes these headers needs C++17 too, whatever its own default.
target_compile_features(driftlab_estimators PUBLIC cxx_std_17)

# What an estimator plugin links: the estimators, built position-independent,
# with the plugin interface (estimators/estimator_plugin.h).
add_library(driftlab_plugin INTERFACE)
target_link_libraries(driftlab_plugin INTERFACE driftlab_estimators)
target_compile_features(driftlab_plugin INTERFACE cxx_std_17)
set_target_properties(driftlab_plugin PROPERTIES EXPORT_NAME plugin INTERFACE_POSITION_INDEPENDENT_CODE ON)

# The headers the SDK installs: the plugin interface and the models a
# plugin may build on, with everything they include; the filter's
# internals (its weighers, tables, settings) stay in the build tree.
set(sdk_entry_headers
  estimator_plugin.h gaussian_pose.h sampled_pose.h dead_reckoning.h odometry_driven_estimator.h
  map_ray_caster.h laser_likelihood.h sonar_model.h statistics.h frame_change.h trajectory_metrics.h
  occupancy_grid.h)
set(sdk_headers "")
set(queue ${sdk_entry_headers})
while(queue)
  list(POP_FRONT queue header)
  if(header IN_LIST sdk_headers)
    continue()
  endif()
  list(APPEND sdk_headers ${header})
  file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${header} includes REGEX "^#include \"estimators/[a-z0-9_]+\.h\"")
  foreach(line ${includes})
    string(REGEX REPLACE "^#include \"estimators/([a-z0-9_]+\.h)\".*$" "\\1" included "${line}")
    list(APPEND queue ${included})
  endforeach()
endwhile()
list(SORT sdk_headers)
list(TRANSFORM sdk_headers PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
install(FILES ${sdk_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/driftlab/estimators COMPONENT sdk)
