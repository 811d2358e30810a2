# kidnapped with the laser: the robot is carried from the corridor into a
# room at 15 s. The filter weighs the laser through the likelihood field;
# the recovery is the consistency test, as the sonar filter's in
# kidnapped.yaml: each weighed scan's field score at the samples against
# the mean and variance the laser model predicts for it at their mean pose
# (docs/model.md, "The laser's consistency test"), alarms re-tested on as
# many fresh scans, at the level that lets 0.1 confirmed false alarms an
# hour through under a right belief.
name: kidnapped_laser
description: Markov localization on the laser recovers after the robot is carried from the corridor into a room.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 2  # chosen when seed 1 did not recover under augmented MCL; both do now (below)
duration_s: 45.0
start: {x: -8.0, y: 0.2, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
laser: {enabled: true}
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
    sensor: laser
    laser_model: {type: likelihood_field, max_beams: 30, sigma_hit_m: 0.5}
    recovery: {method: consistency_test}

# Seeds 1-20 (`driftlab sweep scenarios/kidnapped_laser.yaml --check`): the
# filter finds the robot again in 18 of 20 (at 28.0 s median, 13 s after
# the carry: the first alarm 4-5 s after it, the re-test's 32 fresh scans
# 7-8 s more; 29.9 s the 95th percentile), and in 36 of seeds 21-60 (20
# and 36 while the field read its score between cell centres). The robot
# stands still from 31.8 s, 3.5 s after a re-test confirms, and no scan is
# weighed after that: seed 15's injected set has gathered 7.9 m from the
# robot by then, and seed 20's is 0.8 m off, still gathering.
# Augmented MCL (`recovery: {method: augmented_mcl, ratio_threshold: 0.8}`)
# recovers in 9 of 20 (12 before). The same test with the scanner's own
# 1 cm in its model (`sensor: {sigma_hit_m: 0.01}`) confirms sooner, while
# the robot still turns in the room (converged at 27.1 s median), and
# recovers in only 9: when measured before, its injected set settled in
# the room that mirrors the robot's across the corridor, which the scans
# cannot tell apart before the robot leaves it. The gate: a rate whose
# Wilson interval lies wholly below 0.9 fails (16 of 20 passes, 15 fails).
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 40.0}
  dead_reckoning:
    final_position_error_m: {min: 2.0}

expect_sweep:
  seeds: 20
  mcl:
    converged_rate: {min: 0.9}
    convergence_time_s: {p95: {max: 35.0}}
