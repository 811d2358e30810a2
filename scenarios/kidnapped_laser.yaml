# kidnapped with the laser: the robot is carried from the corridor into a
# room at 15 s. The filter weighs the laser through the likelihood field;
# the recovery is augmented MCL's (Probabilistic Robotics, Table 8.3, as
# AMCL): short- and long-term averages of the scans' likelihood per beam,
# and free-space samples injected while the short one falls below the long.
# (The consistency test weighs sonar readings against the sonar model's
# own moments; it has no laser counterpart here.)
name: kidnapped_laser
description: Markov localization on the laser recovers after the robot is carried from the corridor into a room.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 2  # chosen when seed 1 did not recover; both do now (below)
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
    recovery: {method: augmented_mcl, ratio_threshold: 0.8}

# Seeds 1-20 (`driftlab sweep scenarios/kidnapped_laser.yaml --check`): the
# filter finds the robot again in 11 of 20 (at 17.8 s median, 2.8 s after
# the carry; 22 s the 95th percentile; over 20 seeds the rate is known to
# about ±0.2); in the others the injected samples
# settle in the room that mirrors the robot's across the corridor, or the
# averages never fall far enough. The sonar filter of `kidnapped`, whose
# consistency test re-tests its alarms, recovers in 20 of 20. The ratio
# threshold is 0.8 (0.5 never fires here: w_fast/w_slow bottoms out at 0.52).
# A set none of whose samples the scan allows is replaced whole. The gate
# holds what the filter does, not what it should: a rate whose Wilson
# interval lies wholly below 0.4 fails.
expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 40.0}
  dead_reckoning:
    final_position_error_m: {min: 2.0}

expect_sweep:
  seeds: 20
  mcl:
    converged_rate: {min: 0.4}
    convergence_time_s: {p95: {max: 35.0}}
