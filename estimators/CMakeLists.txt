# The estimators must build without Bullet, urdfdom or yaml-cpp, so that they
# can run on a real robot's logs: Eigen is their only dependency.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(driftlab_estimators STATIC
  pose2.cpp
  frame_change.cpp
  artifact.cpp
  local_perceptual_space.cpp
  map2d.cpp
  map_ray_caster.cpp
  sonar_model.cpp
  sonar_beam.cpp
  free_space.cpp
  sonar_cone_table.cpp
  sonar_likelihood_row.cpp
  trajectory.cpp
  diff_drive_geometry.cpp
  wheel_odometry.cpp
  odometry_driven_estimator.cpp
  dead_reckoning.cpp
  odometry_error_model.cpp
  statistics.cpp
  sample_summary.cpp
  mean_difference.cpp
  calibration.cpp
  error_model_fit.cpp
  umbmark.cpp
  gaussian_pose.cpp
  sample_set.cpp
  inverse_cdf_table.cpp
  sampled_pose.cpp
  monte_carlo_localization.cpp
  trajectory_metrics.cpp
  random_stream.cpp
)
target_include_directories(driftlab_estimators PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(driftlab_estimators PUBLIC Eigen3::Eigen Threads::Threads)
