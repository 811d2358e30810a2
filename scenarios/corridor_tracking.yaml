# Position tracking with sonar (§5): 34 m down the corridor and back from a
# known start, the corridor_long run with the sonar ring on. Dead reckoning
# and the Gaussian pose drift across the corridor as heading error builds;
# Markov localization with samples reads the walls with the sonar model and
# keeps its error bounded. Its odometry model is corridor_long's calibrated
# one; its sonar model is the simulated sonar's, with a 5% uniform share.
name: corridor_tracking
description: Sonar Markov localization keeps the robot in the corridor while odometry drifts.
world: ../worlds/corridor.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 85.0
start: {x: 0.0, y: 0.0, theta: 0.0}
controller: {max_speed_m_s: 0.5, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
sonar: {enabled: true}
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 0.5, move: 14.0}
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
  mcl:
    type: mcl
    count: 500
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
  # The same filter as office_global's and kidnapped's: a broadened sonar
  # model and the consistency test armed. A corridor looks the same all
  # along, the case where injected samples could settle on a mirrored pose;
  # the test must stay quiet while the robot is where the samples are.
  mcl_robust:
    type: mcl
    count: 500
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
    sonar_model: {range_sigma_m: 0.10, uniform_weight: 0.2}
    recovery: {method: consistency_test}

# Seeds 1-10: mcl's ATE 8.1-12.9 mm and largest error 25-40 mm, NEES over
# time 2.0-6.9; mcl_robust's ATE 14-25 mm (the price of its broader model),
# largest error 39-73 mm, NEES 2.5-6.5, and its consistency test never
# alarmed; dead reckoning's ATE 0.07-0.37 m (seed 1: 0.14 m). Bound: ATE under the sonar's
# own range noise, σ = 0.03 m, which many readings averaged should beat; a
# largest error under 0.1 m.
expect:
  mcl:
    ate_rmse_m: {max: 0.03}
    max_position_error_m: {max: 0.10}
    nees_mean: {min: 0.5, max: 10.0}
  mcl_robust:
    ate_rmse_m: {max: 0.05}
    max_position_error_m: {max: 0.15}
  dead_reckoning:
    ate_rmse_m: {min: 0.05}

# Over seeds 1..20 (`driftlab sweep scenarios/corridor_tracking.yaml
# --check`): mcl's ATE 6.9-13.6 mm, mcl_robust's 9.8-23.3 mm, and both held
# their bounds in every seed. The gate: both hold them in at least 0.9 of
# the seeds (judged by the Wilson interval, as in office_global.yaml), with
# the ATE's 95th percentile at most about 1.5 times what the filters do now.
expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    ate_rmse_m: {p95: {max: 0.02}}
  mcl_robust:
    success_rate: {min: 0.9}
    ate_rmse_m: {p95: {max: 0.035}}
