# Down the corridor with hard acceleration. On tile and carpet the tyres hold;
# on the waxed patch (x 15-16.5 m, friction 0.15) a start or stop at 2 m/s²
# asks for more traction than the floor gives: braking, the robot skids on
# past where its encoders say it stopped; starting, the wheels spin. Dead
# reckoning, like the controller that believes its encoders, gets the range
# wrong (§1.4.2's slippage). All units SI.
name: corridor_slip
description: A dash across a waxed patch; slip shows up as range error.
world: ../worlds/corridor.yaml
robot: ../robots/pioneer3dx.urdf
seed: 1
duration_s: 35.0
start: {x: 0.0, y: 0.0, theta: 0.0}

controller:
  max_speed_m_s: 0.8
  accel_m_s2: 2.0
  rot_accel_rad_s2: 2.0
encoders:
  wheel_noise_m2_per_m: 1.0e-7

commands:
  - {at: 0.5, move: 15.3}                      # wheels onto the waxed patch
  - {after: previous, delay: 0.5, move: 0.9}   # start and stop on wax
  - {after: previous, delay: 0.5, move: 2.0}   # and off it again

# The Gaussian uses the model `driftlab calibrate --scenario
# scenarios/corridor_slip.yaml --trials 500` measured on tile: it does not
# know about the wax, and its NEES shows it.
estimators:
  dead_reckoning: {}
  gaussian:
    type: gaussian
    error_model: {k_range_m2_per_m: 4.94121e-08, k_turn_rad2_per_rad: 2.98021e-07, k_drift_rad2_per_m: 1.89308e-06}

# Seeds 1-5: RPE 0.031 m/m and a largest error of 0.14-0.15 m, made on the
# wax; the same run with the patch given tile's friction has RPE 0.0015 m/m
# and a largest error of 0.05 m. The lower bounds fail if the slip goes away.
expect:
  dead_reckoning:
    rpe_trans_m_per_m: {min: 0.015, max: 0.06}
    max_position_error_m: {min: 0.08, max: 0.30}
