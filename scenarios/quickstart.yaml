# The default scenario: a Pioneer 3-DX drives three laps of a 3 m square in
# the room, counter-clockwise, one corner on the carpet. Its wheels are not
# quite what the estimators believe (a slightly worn right tyre, a wider
# axle), and its encoders are noisy, so dead reckoning drifts as it would
# on a real robot. All units SI.
name: quickstart
description: Three laps of a 3 m square in the room, scored against ground truth.
world: ../worlds/room.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 140.0
start: {x: 0.0, y: 0.0, theta: 0.0}

physics: {step_s: 0.005, solver: dantzig}
controller:
  rate_hz: 100
  max_speed_m_s: 0.4
  max_rot_speed_rad_s: 1.0
  accel_m_s2: 0.5
  rot_accel_rad_s2: 2.0
encoders:
  period_s: 0.01
  wheel_noise_m2_per_m: 2.0e-6   # per wheel: 1.4 mm standard deviation per metre rolled
robot_errors:
  left_wheel_radius_scale: 1.0
  right_wheel_radius_scale: 0.9995
  wheel_separation_scale: 1.003
record: {period_s: 0.1}
snapshots: [{at: end}]   # written to the run folder, rendered off-screen with OSMesa

# Each side: move 3 m, then turn 90° left (1.5707963 rad), each once the previous motion is done.
commands:
  - {at: 1.0, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 3.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}

# The Gaussian and sampled poses use what `driftlab calibrate --scenario
# scenarios/quickstart.yaml --trials 500` measured for this robot on tile,
# the systematic correction included.
estimators:
  dead_reckoning: {}                      # Eq 1.1, the notes' straight-then-turn steps
  dead_reckoning_arc: {type: dead_reckoning, integration: arc}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.59228e-07, k_turn_rad2_per_rad: 5.55744e-06, k_drift_rad2_per_m: 3.50712e-05}
    correction: {distance_scale: 0.99973999, turn_scale: 0.9965425, drift_rad_per_m: -0.00173271}
  samples:
    type: samples
    count: 250              # kept small: quickstart is also the runner's benchmark
    error_model: {k_range_m2_per_m: 9.59228e-07, k_turn_rad2_per_rad: 5.55744e-06, k_drift_rad2_per_m: 3.50712e-05}
    correction: {distance_scale: 0.99973999, turn_scale: 0.9965425, drift_rad_per_m: -0.00173271}

# Seeds 1-10 gave dead reckoning final errors of 0.05-0.30 m, ATE 0.06-0.18 m,
# heading errors up to 0.17 rad and RPE up to 0.0055 m/m; a broken odometry
# or controller misses these by metres. The calibrated Gaussian's NEES over
# time ran from 1.2 to 11 (3 is consistent).
expect:
  dead_reckoning:
    final_position_error_m: {max: 0.50}
    ate_rmse_m: {max: 0.30}
    max_heading_error_rad: {max: 0.25}
    rpe_trans_m_per_m: {max: 0.010}
  gaussian:
    ate_rmse_m: {max: 0.30}
    nees_mean: {min: 0.5, max: 25.0}

# The baseline gate (`driftlab compare MAIN PR --check`, or `driftlab sweep
# scenarios/quickstart.yaml --baseline MAIN --check`): over seeds 1-10 the
# Gaussian's NEES over time may not be shown to rise by more than 0.1, nor
# its ATE to grow by more than 2%. Its error model's kR halved (an
# overconfident filter) raises the NEES by 0.17 and is caught; the same
# filter on seeds 11-20 against seeds 1-10 is not.
expect_compare:
  gaussian:
    nees_mean: {rise_at_most: 0.1}
    ate_rmse_m: {worse_by_at_most: 2%}
