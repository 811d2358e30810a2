# office_global with the laser in place of the sonar ring: the robot does
# not know where it starts; 10,000 samples spread over the office's free
# space, weighed by a SICK LMS-200-like scanner (181 beams over 180 degrees,
# 10 scans a second, 8 m) through AMCL's likelihood field: 30 of the beams a
# scan, each scored by its endpoint's distance to the nearest wall (a table
# read, no ray cast). The filter's laser model is broader than the sensor
# (sigma 0.5 m against 0.01 m, a 5% random share).
name: office_global_laser
description: Monte Carlo localization on a laser's likelihood field finds the robot from an unknown start in an office.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 55.0
start: {x: -4.0, y: 0.2, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
laser: {enabled: true}
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 0.5, move: 10.0}
  - {after: previous, delay: 0.5, turn: 1.5707963}
  - {after: previous, delay: 0.5, move: 7.0}

estimators:
  dead_reckoning: {}
  mcl:
    type: mcl
    global: true
    count: 10000
    update_distance_m: 0.1     # AMCL moves its set every 0.2 m or 30°
    update_angle_rad: 0.1
    error_model: {k_range_m2_per_m: 1.0e-4, k_turn_rad2_per_rad: 1.0e-3, k_drift_rad2_per_m: 1.0e-3}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
    sensor: laser
    laser_model: {type: likelihood_field, max_beams: 30, sigma_hit_m: 0.5}

# Seeds 1-20 (`driftlab sweep scenarios/office_global_laser.yaml --check`):
# all 20 converge, at 2.6 s (median; 3.7 s the 95th percentile), twice as
# fast as the sonar ring's 5.1 s in office_global; the ATE after
# convergence 0.047 m on average (95th percentile 0.069 m), against the
# sonar's 0.039 m: a scan is weighed only every 0.1 m of travel (the sonar
# weighs 25 readings a second) and the field's σ is broad. That σ is 0.5 m:
# with 0.2 m (AMCL's default) the set settled on a look-alike place down
# the corridor in 3 seeds of 3; with 0.3 m it converged in 10 of 10, no
# more accurately. The gate: about 1.5 times what the filter does.
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 15.0}
    ate_after_convergence_m: {max: 0.15}

expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    converged_rate: {min: 0.9}
    ate_after_convergence_m: {p95: {max: 0.12}, mean: {max: 0.09}}
