# Errands in the office, each a goal given in an artifact's frame (§6.1.4):
# 1 m in front of door 2 facing it, through it into the room and back out,
# to the T-junction facing north, and up the north corridor to face door 7.
# The robot steers on its Gaussian pose (`driftlab calibrate --trials 500` on
# this floor's tile);
# the runner reports how far, by ground truth, it ended from each goal. In a
# door's frame x runs along the wall and y points out of the room it serves.
name: office_goto
description: Goals in doors' and a junction's frames, steered on the Gaussian pose.
world: ../worlds/office.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 110.0
start: {x: -8.0, y: 0.0, theta: 0.0}
controller: {max_speed_m_s: 0.4, accel_m_s2: 0.5, max_rot_speed_rad_s: 1.0, rot_accel_rad_s2: 2.0}
sonar: {enabled: true}   # the 16-transducer ring, one firing each 40 ms (readings in sonar.csv)
encoders:
  wheel_noise_m2_per_m: 2.0e-6

commands:
  - {at: 0.5, goto: {artifact: door_2, offset: [0.0, -1.0, 1.5707963], estimator: gaussian}}
  - {after: previous, delay: 0.5, goto: {artifact: door_2, offset: [0.0, 1.0, 1.5707963], estimator: gaussian}}
  - {after: previous, delay: 0.5, goto: {artifact: door_2, offset: [0.0, -1.0, -1.5707963], estimator: gaussian}}
  - {after: previous, delay: 0.5, goto: {artifact: junction_1, offset: [0.0, 0.0, 1.5707963], estimator: gaussian}}
  - {after: previous, delay: 0.5, goto: {artifact: door_7, offset: [0.0, 1.0, -1.5707963], estimator: gaussian}}

estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 9.59746e-07, k_turn_rad2_per_rad: 5.69194e-06, k_drift_rad2_per_m: 3.50747e-05}
    correction: {distance_scale: 0.9999556, turn_scale: 0.99978317, drift_rad_per_m: -0.0002445}

# Seeds 1-10: the three goals at door 2 within 0.064 m; the junction (8.5 m
# further on) within 0.51 m and door 7 within 0.75 m, odometry's drift;
# headings within 0.08 rad. NEES over time 1.3-5.7.
expect:
  goals:
    max_position_error_m: {max: 1.0}
    max_heading_error_rad: {max: 0.15}
  gaussian:
    nees_mean: {min: 0.5, max: 10.0}
