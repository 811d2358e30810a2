# UMBmark (Borenstein and Feng, 1996) on a Pioneer built with the two errors
# the test is made to find: its right wheel 0.5% larger than its left
# (Ed = 1.005) and its wheels 2% further apart than the odometry believes
# (Eb = 1.02). `driftlab umbmark scenarios/umbmark.yaml` drives 4 m squares by
# odometry, 5 clockwise and 5 counter-clockwise, finds Ed and Eb from where
# the robot really stops, and drives them again with the corrected odometry.
# `driftlab run` drives one counter-clockwise square.
name: umbmark
description: One 4 m square by odometry, on a robot with Ed = 1.005 and Eb = 1.02.
world: ../worlds/hall.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 60.0
start: {x: -2.0, y: -2.0, theta: 0.0}
physics: {step_s: 0.005, solver: dantzig}
controller: {rate_hz: 100, max_speed_m_s: 0.4, max_rot_speed_rad_s: 1.0, accel_m_s2: 0.5, rot_accel_rad_s2: 2.0,
             heading_tolerance_rad: 0.0005}   # a turn stops within 0.03 deg of its goal by odometry
encoders:
  period_s: 0.01
  wheel_noise_m2_per_m: 2.0e-6
robot_errors:
  left_wheel_radius_scale: 0.99750623    # 2/(1 + Ed)
  right_wheel_radius_scale: 1.00249377   # 2·Ed/(1 + Ed): right over left = 1.005
  wheel_separation_scale: 1.02           # Eb
record: {period_s: 0.1}
estimators:
  dead_reckoning: {}
expect:
  dead_reckoning:
    final_position_error_m: {min: 0.05}  # the odometry's own belief misses the truth: what UMBmark measures
commands:
  - {at: 1.0, move: 4.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 4.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 4.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 4.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
