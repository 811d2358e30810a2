# The sonar EKF of examples/ekf_plugin in Python (sonar_ekf.py), a program
# driftlab talks to over its pipe protocol, on corridor_tracking's route: 34 m down
# the corridor and back from a known start with the sonar ring on. The
# Gaussian pose of the same odometry model drifts across the corridor as its
# heading error builds; the EKF reads the walls and keeps its error bounded.
# The program runs in this file's folder.
name: corridor_python_ekf
description: An EKF in Python, over the pipe protocol, on sonar ranges keeps the robot in the corridor while odometry drifts.
world: corridor
robot: pioneer3dx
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
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
    correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
  ekf:
    type: process
    command: [python3, sonar_ekf.py]
    params:
      error_model: {k_range_m2_per_m: 9.45902e-07, k_turn_rad2_per_rad: 5.83784e-06, k_drift_rad2_per_m: 3.57285e-05}
      correction: {distance_scale: 0.99995398, turn_scale: 0.99978606}
      range_sigma_m: 0.05
      gate: 3.0

# Seeds 1-20 (driftlab sweep ... --seeds 1..20): the EKF's ATE 9-14 mm, its
# largest error 27-46 mm (p95), mean NEES 2.8 (consistent for 3 dof); the
# Gaussian pose's ATE 0.06-0.27 m. Bounds: ATE under the sonar's own range
# noise, a largest error under 0.1 m, and the Gaussian's drift, which the EKF
# is there to remove.
expect:
  ekf:
    ate_rmse_m: {max: 0.03}
    max_position_error_m: {max: 0.10}
    nees_mean: {min: 0.5, max: 10.0}
  gaussian:
    ate_rmse_m: {min: 0.04}

expect_sweep:
  seeds: 20
  ekf:
    success_rate: {min: 0.9}
    ate_rmse_m: {mean: {max: 0.02}}
    nees_consistent: true
