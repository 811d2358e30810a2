# Odometry with known errors, for driftlab fit: the encoders err exactly as
# the notes' model says (encoders.model: kR, kθ, kD and a systematic distance
# and turn scale), not as the wheels roll, so a fit over this run's log must
# find these numbers again. The robot drives 2.5 m squares counter-clockwise
# and clockwise, each followed by two full spins the same way, for 21 minutes:
# straight stretches for kR and kD, turns in place for kθ, and turn errors that
# cancel from one square to the next, so it stays in the room.
#   driftlab run scenarios/fit_drive.yaml --record --out runs/fit
#   driftlab fit runs/fit/replay.yaml --window-s 0.5 --systematic
name: fit_drive
description: Twenty-one minutes of squares and spins on odometry with known errors, for driftlab fit.
world: ../worlds/room.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 1260.0
start: {x: 0.0, y: 0.0, theta: 0.0}
physics: {step_s: 0.005, solver: dantzig}
controller: {rate_hz: 100, max_speed_m_s: 0.4, max_rot_speed_rad_s: 1.0, accel_m_s2: 0.5, rot_accel_rad_s2: 2.0}
encoders:
  period_s: 0.01
  model:
    k_range_m2_per_m: 2.0e-6      # 2 mm²/m
    k_turn_rad2_per_rad: 1.0e-5   # 0.00057 deg²/deg
    k_drift_rad2_per_m: 4.0e-5    # 0.13 deg²/m
    distance_scale: 1.01          # the robot moves 1% further than its odometry says
    turn_scale: 0.99              # and turns 1% less
record: {period_s: 0.1}
estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 2.0e-6, k_turn_rad2_per_rad: 1.0e-5, k_drift_rad2_per_m: 4.0e-5}
    correction: {distance_scale: 1.01, turn_scale: 0.99}
expect:
  gaussian:
    nees_mean: {min: 1.0, max: 9.0}
commands:
  - {at: 1.0, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, turn: 12.5663706}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, move: 2.5}
  - {after: previous, delay: 0.5, turn: -1.5707963}
  - {after: previous, delay: 0.5, turn: -12.5663706}
