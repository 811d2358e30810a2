# The 1 m square of square_tile.yaml, on the room's rug made slippery
# (friction 0.35) and driven with hard starts and stops (3 m/s², 12 rad/s²):
# the tyres slip, as on the notes' pile rugs (§1.4.2), so odometry errs more.
# The Gaussian and sampled poses use the error model that
# `driftlab calibrate --scenario scenarios/square_carpet.yaml --surface carpet
# --trials 500` measured for these conditions: calibrated on the surface the
# robot runs on, their uncertainty should still cover the error.
name: square_carpet
description: Three laps of a 1 m square on a slippery rug with hard starts; slip widens the error model.
world: ../worlds/room.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 70.0
start: {x: 3.0, y: 2.0, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 3.0, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 12.0}
surfaces:
  carpet: {friction: 0.35}   # a loose rug: hard starts and stops slip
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
    error_model: {k_range_m2_per_m: 2.49794e-06, k_turn_rad2_per_rad: 5.82741e-06, k_drift_rad2_per_m: 3.59651e-05}
    correction: {distance_scale: 1.0002833, turn_scale: 0.99989784}
  samples:
    type: samples
    count: 1000
    error_model: {k_range_m2_per_m: 2.49794e-06, k_turn_rad2_per_rad: 5.82741e-06, k_drift_rad2_per_m: 3.59651e-05}
    correction: {distance_scale: 1.0002833, turn_scale: 0.99989784}

# Seeds 1-20: final errors up to 0.06 m; NEES over time 6-8 on average and up
# to 10.5: slip comes in bursts at starts and stops, not in proportion to the
# distance as Eq 1-8 assumes, so even a model calibrated on the rug is
# overconfident here. At least 58% of the time inside the 95% ellipse.
expect:
  dead_reckoning:
    final_position_error_m: {max: 0.12}
  gaussian:
    nees_mean: {min: 0.5, max: 13.0}
    in_95_ellipse_fraction: {min: 0.45}
  samples:
    nees_mean: {min: 0.5, max: 13.0}
