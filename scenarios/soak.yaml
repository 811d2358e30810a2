# A day in the office (the soak run): the robot runs errands on a loop for
# 24 hours of simulated time, from the west end of the main corridor past
# door 2 to the T-junction, up the north corridor to door 7, and back, about
# 43 m a lap (some 650 laps), steering on its Markov localization (mcl,
# tracking from the known start, with the consistency test armed). Beside it dead reckoning
# drifts without bound and the Gaussian pose's covariance grows for a day.
# What is checked is that nothing wears out: resident memory stays flat
# after the first hour (expect_memory), no estimate goes NaN (any would fail
# the run), and the filter is still on the robot at the end. The trajectories
# stream into the run folder; the run keeps only the last 3000 records.
#   ./build/tools/driftlab run scenarios/soak.yaml                (the day, once)
#   ./build/tools/driftlab run scenarios/soak.yaml --set duration_s=1200 \
#       --set expect_memory.every_s=60 --set expect_memory.after_s=300   (CI's 20 minutes)
name: soak
description: 24 hours of errands in the office on a repeating script, localization running.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 86400.0
start: {x: -8.0, y: 0.0, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
sonar: {enabled: true}
encoders:
  wheel_noise_m2_per_m: 2.0e-6
record: {period_s: 1.0}   # 86,400 records; sonar.csv still gets every reading (2.2 million)

commands:
  - {at: 0.5, goto: {artifact: door_2, offset: [0.0, -1.0, 1.5707963], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: junction_1, offset: [0.0, 0.0, 1.5707963], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: door_7, offset: [0.0, 1.0, -1.5707963], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: junction_1, offset: [0.0, 0.0, 3.1415927], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: door_2, offset: [0.0, -1.0, 3.1415927], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: door_1, offset: [0.0, -1.0, 0.0], estimator: mcl}}
  - {after: previous, delay: 0.5, goto: {artifact: door_2, offset: [0.0, -1.0, 1.5707963], estimator: mcl}}
# junction, door 7, junction, door 2, door 1, door 2, junction, ...: no leg
# longer than 8.5 m. A goto's legs are open loop (aimed on the estimate, then
# driven on odometry), so a long leg ends off the corridor's centre line; on
# a first version with a 13.5 m leg the robot ended one 0.2 m from a wall
# after 23.6 hours, caught the wall turning there, and mcl lost it.
repeat_commands: {from: 1}

estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.59746e-07, k_turn_rad2_per_rad: 5.69194e-06, k_drift_rad2_per_m: 3.50747e-05}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
  mcl:
    type: mcl
    count: 500
    error_model: {k_range_m2_per_m: 9.59746e-07, k_turn_rad2_per_rad: 5.69194e-06, k_drift_rad2_per_m: 3.50747e-05}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}
    # The consistency test's thresholds for a day, not a minute: at
    # office_global's one-sided 0.1% (z 3.09, slow_z 2.33) a day's 2.2
    # million readings gave five false alarms, and the samples one of them
    # injected won, losing the robot for five hours. At 1e-6 and 1e-5 a day
    # should see none (a kidnapping would take a few more readings to show).
    recovery: {method: consistency_test, z: 4.75, slow_z: 4.26}
    sonar_model: {range_sigma_m: 0.10, uniform_weight: 0.2}

expect:
  mcl:
    ate_rmse_m: {max: 0.1}
    final_position_error_m: {max: 0.3}
expect_memory: {every_s: 600, after_s: 3600, max_growth: 0.05}
snapshots: [{at: end}]
