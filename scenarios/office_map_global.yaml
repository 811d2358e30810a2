# office_global on the office as a SLAM map would hold it: the world is the
# map_server map worlds/office_map.yaml (made with `driftlab map
# worlds/office.yaml --out worlds/office_map.yaml`), a 0.05 m occupancy grid.
# The simulator's walls are its occupied cells merged into boxes; the
# filter's free space is its free cells, its sonar cone table is cast
# against the same boxes. Everything else is office_global's: the robot
# does not know where it starts, 10,000 samples over the free space.
name: office_map_global
description: Monte Carlo localization finds the robot from an unknown start in an office known only as an occupancy grid.
world: ../worlds/office_map.yaml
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

expect:
  mcl:
    converged: {min: 1}
    convergence_time_s: {max: 30.0}
    ate_after_convergence_m: {max: 0.1}

# Over seeds 1..20 (`driftlab sweep scenarios/office_map_global.yaml --check`):
# all 20 converge, at 5.1 s (median) to 8.0 s (95th percentile); the ATE
# after convergence has its 95th percentile at 0.056 m and its mean at
# 0.040 m, as on the office drawn in walls (office_global). The gate is
# office_global's.
expect_sweep:
  seeds: 20
  mcl:
    success_rate: {min: 0.9}
    converged_rate: {min: 0.9}
    ate_after_convergence_m: {p95: {max: 0.075}, mean: {max: 0.05}}
