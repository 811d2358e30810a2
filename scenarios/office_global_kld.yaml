# Global localization (§5.1) as office_global, with KLD-adaptive sample
# counts (Fox 2003, as AMCL): the filter starts with 10,000 samples spread
# over the office's free space, and at each resampling keeps as many as the
# bins (0.5 m, 10°) they occupy call for, at least 500. Spread, the set
# needs its 10,000; gathered on the robot, a few hundred.
name: office_global_kld
description: Monte Carlo localization with KLD-adaptive sample counts finds the robot from an unknown start in an office.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 55.0
start: {x: -4.0, y: 0.2, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
sonar: {enabled: true}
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
    min_count: 500
    max_count: 10000
    update_distance_m: 0.1     # AMCL moves its set every 0.2 m or 30°
    update_angle_rad: 0.1
    error_model: {k_range_m2_per_m: 1.0e-4, k_turn_rad2_per_rad: 1.0e-3, k_drift_rad2_per_m: 1.0e-3}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
    recovery: {method: consistency_test}
    sonar_model: {range_sigma_m: 0.10, uniform_weight: 0.2}

# Seeds 1-20: all 20 converge (within 0.3 m and 10° for good), at
# 3.9-16.0 s; ATE after convergence 0.025-0.064 m, on 1584 samples on
# average over seeds 1-5 (OfficeGlobalKld.ConvergesAsOftenAsTheFixedCount...).
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 30.0}
    ate_after_convergence_m: {max: 0.1}

# Over seeds 1..20 (`driftlab sweep scenarios/office_global_kld.yaml --check`):
# runs that held every bound above, converged runs and the worst-case accuracy
# after convergence: office_global's gate before it was raised. Rates are judged by their Wilson 95% interval, so this
# gate fails when the sweep shows the rate is below 0.9 (16 of 20 still
# passes); the localization test holds the sweep to 18 of 20 as well.
expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    converged_rate: {min: 0.9}
    ate_after_convergence_m: {p95: {max: 0.1}, mean: {max: 0.06}}
