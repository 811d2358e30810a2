# Down the 20 m corridor and back on tile: 34 m of straight travel and two
# half turns, where the heading error (drift, kD) comes to dominate the
# position error, as §1.4.2 says it will. The Gaussian and sampled poses use
# the error model `driftlab calibrate --scenario scenarios/corridor_long.yaml`
# measured for this robot (--trials 500, on tile). All units SI.
name: corridor_long
description: 34 m down the corridor and back; heading error dominates.
world: ../worlds/corridor.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 85.0
start: {x: 0.0, y: 0.0, theta: 0.0}
controller: {max_speed_m_s: 0.5, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 0.5, move: 14.0}                       # stops short of the waxed patch at x 15 m
  - {after: previous, delay: 0.5, turn: 3.1415927}
  - {after: previous, delay: 0.5, move: 14.0}
  - {after: previous, delay: 0.5, turn: 3.1415927}
  - {after: previous, delay: 0.5, move: 3.0}

estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
  samples:
    type: samples
    count: 1000
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}

# Seeds 1-20: final errors up to 0.47 m, mostly across the corridor; NEES over
# time 3.1-3.8 on average, 1.15 to 8.9; at least 53% of the time inside the
# 95% ellipse.
expect:
  dead_reckoning:
    final_position_error_m: {max: 0.70}
  gaussian:
    final_position_error_m: {max: 0.70}
    nees_mean: {min: 0.5, max: 10.0}
    in_95_ellipse_fraction: {min: 0.4}
  samples:
    nees_mean: {min: 0.5, max: 10.0}
