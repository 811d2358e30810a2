# corridor_tracking with the laser in place of the sonar ring: 34 m down
# the corridor and back from a known start. Both filters weigh the laser's
# scans, AMCL's two ways: `mcl` through the likelihood field (30 beams a
# scan, a table read each), `mcl_beam` through the beam model (10 beams, a
# ray cast each in the map, the four-part mixture). Their odometry model is
# corridor_long's calibrated one.
name: corridor_tracking_laser
description: Laser Markov localization, likelihood field and beam model, keeps the robot in the corridor while odometry drifts.
world: ../worlds/corridor.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 85.0
start: {x: 0.0, y: 0.0, theta: 0.0}
controller: {max_speed_m_s: 0.5, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
laser: {enabled: true}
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
    sensor: laser
    laser_model: {type: likelihood_field, max_beams: 30}
  mcl_beam:
    type: mcl
    count: 500
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
    sensor: laser
    laser_model: {type: beam, max_beams: 10}
# Seeds 1-20 (`driftlab sweep scenarios/corridor_tracking_laser.yaml
# --check`): the field's ATE 6.3 mm on average (95th percentile 9.8 mm);
# the beam model's 4.4 mm (95th percentile 6.0 mm), a ray cast a beam. The
# field's σ is AMCL's default, 0.2 m; with 0.1 m its ATE is 3.0 mm on
# average. Until the field read its cells' signed roots of the score
# between their centres, it read the score itself, which is level across a
# face on a cell line for half a cell either side: 10.9 mm at σ 0.2 m,
# 5.9 mm at 0.1 m. Dead reckoning: 0.15 m. The gate: every run within
# about 2.5 times the worst seen, in at least 0.9 of the seeds, and the
# ATE's 95th percentile under about 1.5 times what the filters do (the
# level read's 17 mm fails it).
expect:
  mcl:
    ate_rmse_m: {max: 0.03}
    max_position_error_m: {max: 0.09}
  mcl_beam:
    ate_rmse_m: {max: 0.015}
    max_position_error_m: {max: 0.03}
  dead_reckoning:
    ate_rmse_m: {min: 0.05}

expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    ate_rmse_m: {p95: {max: 0.015}}
  mcl_beam:
    success_rate: {min: 0.9}
    ate_rmse_m: {p95: {max: 0.01}}

# The baseline gate (`driftlab sweep scenarios/corridor_tracking_laser.yaml
# --baseline MAIN --check`): over seeds 1-20 neither filter's ATE nor its
# rotational drift (RPE, rad/m) may be shown to grow by more than 5%: the
# field's σ doubled (0.4 m) doubles the field filter's ATE (p 1e-7) and
# grows its RPE by 24% (p 3e-8).
expect_compare:
  mcl:
    ate_rmse_m: {worse_by_at_most: 5%}
    rpe_rot_rad_per_m: {worse_by_at_most: 5%}
  mcl_beam:
    ate_rmse_m: {worse_by_at_most: 5%}
    rpe_rot_rad_per_m: {worse_by_at_most: 5%}
