# The kidnapped robot (§5): Markov localization tracks the robot from a known
# start along the office's main corridor; at 15 s, stopped, the robot is
# picked up and set down in a room south of the corridor, where it turns
# round once and drives on. Nothing tells the filter: its wheels saw
# nothing, and its samples are all in the corridor. Its consistency test
# finds the readings far worse than its samples predict and mixes in
# samples from free space, which the readings then sort out. (Carried from
# one corridor to the look-alike north corridor instead, the readings fit
# the wrong corridor about as well and neither test fires: see the README.)
name: kidnapped
description: Markov localization recovers after the robot is carried from the corridor into a room.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 45.0
start: {x: -8.0, y: 0.2, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
sonar: {enabled: true}
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 0.5, move: 5.0}
  - {at: 16.0, turn: 6.2831853}
  - {after: previous, delay: 0.5, move: 3.0}

kidnap:
  - {at: 15.0, to: {x: -1.0, y: -2.5, theta: 0.0}}

estimators:
  dead_reckoning: {}
  mcl:
    type: mcl
    count: 10000
    update_distance_m: 0.1
    update_angle_rad: 0.1
    error_model: {k_range_m2_per_m: 1.0e-4, k_turn_rad2_per_rad: 1.0e-3, k_drift_rad2_per_m: 1.0e-3}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
    sonar_model: {range_sigma_m: 0.10, uniform_weight: 0.2}
    recovery: {method: consistency_test}

# Seeds 1-20: the test alarms 0.7-2.1 s after the kidnapping, the re-test on
# the next 32 readings (1.3 s) confirms it, and 41-58% of the set is
# replaced (1 − e^D̄ of it, D̄ the re-test's mean log-likelihood deficit); on
# seed 16 the first alarm is not confirmed and the next, 2.6 s later, is.
# All 20 re-converge, at 26.8-30.5 s (once the robot drives out of its
# turn); ATE after that 0.017-0.049 m.
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 40.0}
  dead_reckoning:
    final_position_error_m: {min: 2.0}

# Over seeds 1..20 (`driftlab sweep scenarios/kidnapped.yaml --check`): see
# office_global.yaml for how the rates are judged; the re-convergence time's
# 95th percentile was 30.3 s, bounded at 35 s.
expect_sweep:
  seeds: 20
  mcl:
    converged_rate: {min: 0.9}
    convergence_time_s: {p95: {max: 35.0}}
