# Written by driftlab run --record. `driftlab replay replay.yaml` runs this log
# through the run's estimators and gives its estimates bit for bit.
name: office_global
seed: 1
robot: ../robots/pioneer3dx.urdf
world: ../worlds/office.yaml
start: {x: -4.0, y: 0.2, theta: 0.0}
estimators:
  dead_reckoning: {}
  mcl:
    type: mcl
    global: true
    count: 10000
    update_distance_m: 0.1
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
sonar: {enabled: true, file: log/sonar.txt}
odometry:
  file: log/encoders.txt
  format: ticks
truth:
  file: log/truth.txt
  format: plain
end_s: 2
