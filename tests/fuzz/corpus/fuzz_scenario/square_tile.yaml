# A 1 m square, three laps counter-clockwise, on the room's tile: the
# Gaussian and sampled poses beside dead reckoning, with the error model that
# `driftlab calibrate --scenario scenarios/square_tile.yaml` measured for this
# robot on tile (--trials 500). The simulated robot's wheels match the URDF; its
# encoders are noisy, so the estimators' uncertainty should cover the error.
name: square_tile
description: Three laps of a 1 m square on tile; NEES checks the Gaussian's honesty.
world: ../worlds/room.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 70.0
start: {x: -1.0, y: -1.0, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 1.0, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 1.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}

estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.59746e-07, k_turn_rad2_per_rad: 5.69194e-06, k_drift_rad2_per_m: 3.50747e-05}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317}
  samples:
    type: samples
    count: 1000
    error_model: {k_range_m2_per_m: 9.59746e-07, k_turn_rad2_per_rad: 5.69194e-06, k_drift_rad2_per_m: 3.50747e-05}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317}

# Seeds 1-20: final errors up to 0.046 m; NEES over time 3.4 on average
# (3 is consistent), 1.1 to 7; at least 72% of the time inside the 95% ellipse.
expect:
  dead_reckoning:
    final_position_error_m: {max: 0.10}
  gaussian:
    final_position_error_m: {max: 0.10}
    nees_mean: {min: 0.5, max: 8.0}
    in_95_ellipse_fraction: {min: 0.6}
  samples:
    nees_mean: {min: 0.5, max: 8.0}
    in_95_ellipse_fraction: {min: 0.6}
