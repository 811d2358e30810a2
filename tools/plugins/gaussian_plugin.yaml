# SPDX-License-Identifier: Apache-2.0
# The Gaussian-pose plugin built here (CMakeLists.txt) beside the built-in
# Gaussian pose of the same model, on a 2 m square in the shipped room: the
# two must agree, so a change of yours that moves the plugin's ATE away from
# the built-in's is a change of the model, not of the plumbing.
#   driftlab run gaussian_plugin.yaml
name: gaussian_plugin
description: The Gaussian-pose plugin beside the built-in Gaussian pose.
world: room
robot: pioneer3dx
seed: 1
duration_s: 40.0
start: {x: -1.0, y: -1.0, theta: 0.0}
commands:
  - {at: 0.5, move: 2.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.0}
estimators:
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 1.0e-6, k_turn_rad2_per_rad: 5.0e-6, k_drift_rad2_per_m: 3.0e-5}
  plugin:
    type: plugin
    library: build/libdriftlab_gaussian_plugin.so
    estimator: gaussian
    params:
      error_model: {k_range_m2_per_m: 1.0e-6, k_turn_rad2_per_rad: 5.0e-6, k_drift_rad2_per_m: 3.0e-5}
      correction: {distance_scale: 1.0, turn_scale: 1.0, drift_rad_per_m: 0.0}
expect:
  plugin:
    ate_rmse_m: {max: 0.5}
