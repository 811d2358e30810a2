# Global localization (§5.1): the robot does not know where it starts. Its
# Markov localization spreads 10,000 samples uniformly over the office's free
# space (every room and corridor, every heading) and lets the sonar ring sort
# them out while the robot drives east along the main corridor past its doors,
# turns at the T-junction and goes up the north corridor.
#
# The filter's own models are broader than the truth on purpose: a sonar σ of
# 0.1 m with a 20% uniform share (the simulated sonar has 0.03 m and none),
# and an odometry error model about 100 times the calibrated one. With the
# sensor's own σ the set collapses within seconds onto whichever samples
# happen to lie nearest the robot, and with the calibrated odometry it cannot
# move from there: 2 seeds of 3 then settled on a wrong pose. Roughening
# after each resampling (the default, 0.5) keeps the set diverse; the
# consistency test is armed, as a robot would run it.
name: office_global
description: Monte Carlo localization finds the robot from an unknown start in an office.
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
    count: 10000
    update_distance_m: 0.1     # AMCL moves its set every 0.2 m or 30°
    update_angle_rad: 0.1
    error_model: {k_range_m2_per_m: 1.0e-4, k_turn_rad2_per_rad: 1.0e-3, k_drift_rad2_per_m: 1.0e-3}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
    recovery: {method: consistency_test}
    sonar_model: {range_sigma_m: 0.10, uniform_weight: 0.2}

# Seeds 1-20: all 20 converge (within 0.3 m and 10° for good), at
# 4.5-16.2 s; ATE after convergence 0.026-0.059 m; no recovery fired.
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 30.0}
    ate_after_convergence_m: {max: 0.1}

# Over seeds 1..20 (`driftlab sweep scenarios/office_global.yaml --check`):
# runs that held every bound above, converged runs and the accuracy after
# convergence (its 95th percentile 0.048 m and mean 0.039 m, bounded at
# about 1.5 and 1.3 times those). Rates are judged by their Wilson 95% interval, so this
# gate fails when the sweep shows the rate is below 0.9 (16 of 20 still
# passes); the localization test holds the sweep to 18 of 20 as well.
expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    converged_rate: {min: 0.9}
    ate_after_convergence_m: {p95: {max: 0.075}, mean: {max: 0.05}}
