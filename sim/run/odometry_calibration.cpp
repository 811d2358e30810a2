// SPDX-License-Identifier: Apache-2.0
#include "sim/run/odometry_calibration.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "estimators/dead_reckoning.h"
#include "estimators/random_stream.h"
#include "estimators/statistics.h"
#include "sim/physics/drive_controller.h"
#include "sim/physics/physics_world.h"
#include "sim/physics/robot_body.h"
#include "sim/physics/wheel_encoders.h"

namespace driftlab {

namespace {

struct TrialMeasurement {
  CalibrationPair range;
  double drift_rad = 0.0;  // true minus encoder heading change over the move
  CalibrationPair turn;
};

// One trial: move, then turn, each until the controller says done.
class CalibrationTrial {
 public:
  CalibrationTrial(const Scenario& scenario, const WorldDescription& world, std::uint64_t seed)
      : scenario_(scenario),
        physics_(world, scenario.physics),
        robot_(physics_, scenario.robot, {}, scenario.robot_errors),
        nominal_(scenario.robot.nominal_geometry()),
        encoders_(nominal_.ticks_per_wheel_rev, nominal_.wheel_radius_m, scenario.encoder_noise,
                  RandomStream(seed, "wheel_encoders")),
        controller_(scenario.controller, nominal_, scenario.robot.drive.max_wheel_speed_rad_s, {}),
        odometry_("calibration_odometry", nominal_, {}, OdometryIntegration::kArc) {
    reading_ = encoders_.sample(0.0, 0.0, 0.0);
    odometry_.on_encoder(reading_);
  }

  TrialMeasurement run(const SimulatedCalibrationSettings& settings) {
    TrialMeasurement m;
    settle();
    Pose2 truth0 = robot_.X_map_base(), odo0 = odometry_.pose_map_base();
    controller_.move(settings.move_m);
    until_done();
    settle();
    Pose2 truth1 = robot_.X_map_base(), odo1 = odometry_.pose_map_base();
    m.range = {odo0.distance_to(odo1), truth0.distance_to(truth1)};
    m.drift_rad = wrap_angle((truth1.theta_rad - truth0.theta_rad) - (odo1.theta_rad - odo0.theta_rad));

    const double encoder_turn_start = turned_odometry_rad_, true_turn_start = turned_truth_rad_;
    controller_.turn(settings.turn_rad);
    until_done();
    settle();
    m.turn = {turned_odometry_rad_ - encoder_turn_start, turned_truth_rad_ - true_turn_start};
    return m;
  }

 private:
  void step() {
    const std::int64_t encoder_every = scenario_.steps_per_encoder_sample();
    const std::int64_t control_every = scenario_.steps_per_control_update();
    const double t = static_cast<double>(step_) * scenario_.physics.step_s;
    if (step_ % encoder_every == 0) {
      reading_ = encoders_.sample(t, robot_.left_wheel_angle_rad(), robot_.right_wheel_angle_rad());
      const double heading_before = odometry_.pose_map_base().theta_rad;
      odometry_.on_encoder(reading_);
      turned_odometry_rad_ += wrap_angle(odometry_.pose_map_base().theta_rad - heading_before);
    }
    if (step_ % control_every == 0) {
      const WheelSpeedSetpoints setpoints = controller_.update(reading_);
      robot_.set_wheel_speed_targets(setpoints.left_rad_s, setpoints.right_rad_s, static_cast<int>(control_every));
    }
    const double heading_before = robot_.X_map_base().theta_rad;
    physics_.step();
    robot_.after_step();
    turned_truth_rad_ += wrap_angle(robot_.X_map_base().theta_rad - heading_before);
    ++step_;
  }
  void until_done() {
    const std::int64_t limit = step_ + static_cast<std::int64_t>(120.0 / scenario_.physics.step_s);
    step();
    while (!controller_.motion_done()) {
      if (step_ > limit) throw std::runtime_error("calibration: a motion did not finish within 120 s of simulated time");
      step();
    }
  }
  void settle() {
    for (int i = 0; i < static_cast<int>(0.5 / scenario_.physics.step_s); ++i) step();
  }

  const Scenario& scenario_;
  PhysicsWorld physics_;
  RobotBody robot_;
  DiffDriveGeometry nominal_;
  WheelEncoders encoders_;
  DriveController controller_;
  DeadReckoning odometry_;
  EncoderReading reading_;
  std::int64_t step_ = 0;
  double turned_odometry_rad_ = 0.0;
  double turned_truth_rad_ = 0.0;
};

std::string format_interval(double value, double low, double high) {
  char text[96];
  std::snprintf(text, sizeof text, "%.4g [%.4g, %.4g]", value, low, high);
  return text;
}

}  // namespace

SimulatedCalibration calibrate_in_simulation(const Scenario& scenario, const SimulatedCalibrationSettings& settings) {
  if (settings.trials < 2) throw std::invalid_argument("calibration needs at least 2 trials");
  WorldDescription world = scenario.world;
  if (settings.surface) {
    const std::size_t index = world.find_surface(*settings.surface);
    if (index == world.surfaces.size()) {
      throw std::invalid_argument("world '" + world.name + "' has no surface '" + *settings.surface + "'");
    }
    world.floor_surface_index = index;
  }
  world.floor_regions.clear();  // the whole floor is the chosen surface
  world.walls.clear();          // and nothing is in the way
  world.boxes.clear();

  SimulatedCalibration result;
  result.surface = world.surfaces[world.floor_surface_index].name;
  result.trials = settings.trials;
  std::vector<CalibrationPair> ranges, turns;
  std::vector<double> drifts;
  for (int trial = 0; trial < settings.trials; ++trial) {
    CalibrationTrial run(scenario, world, scenario.seed + static_cast<std::uint64_t>(trial));
    const TrialMeasurement m = run.run(settings);
    ranges.push_back(m.range);
    turns.push_back(m.turn);
    drifts.push_back(m.drift_rad);
  }
  result.range = calibrate(ranges, settings.move_m);
  result.turn = calibrate(turns, settings.turn_rad);

  double mean = 0.0, sum_sq = 0.0;
  for (const double d : drifts) mean += d;
  mean /= static_cast<double>(drifts.size());
  for (const double d : drifts) sum_sq += (d - mean) * (d - mean);
  const double n = static_cast<double>(drifts.size());
  result.drift_mean_rad_per_m = mean / settings.move_m;
  result.drift_variance_rad2_per_m = sum_sq / (n - 1.0) / settings.move_m;
  result.drift_variance_low = (n - 1.0) * result.drift_variance_rad2_per_m / chi_square_quantile(0.975, n - 1.0);
  result.drift_variance_high = (n - 1.0) * result.drift_variance_rad2_per_m / chi_square_quantile(0.025, n - 1.0);

  result.model.k_range_m2_per_m = result.range.variance_per_unit;
  result.model.k_turn_rad2_per_rad = result.turn.variance_per_unit;
  result.model.k_drift_rad2_per_m = result.drift_variance_rad2_per_m;
  result.correction.distance_scale = result.range.systematic_scale;
  result.correction.turn_scale = result.turn.systematic_scale;
  result.correction.drift_rad_per_m = result.drift_mean_rad_per_m;
  return result;
}

std::string SimulatedCalibration::yaml_block() const {
  char text[512];
  std::snprintf(text, sizeof text,
                "error_model: {k_range_m2_per_m: %.6g, k_turn_rad2_per_rad: %.6g, k_drift_rad2_per_m: %.6g}\n"
                "correction: {distance_scale: %.8g, turn_scale: %.8g, drift_rad_per_m: %.6g}\n",
                model.k_range_m2_per_m, model.k_turn_rad2_per_rad, model.k_drift_rad2_per_m,
                correction.distance_scale, correction.turn_scale, correction.drift_rad_per_m);
  return text;
}

std::string SimulatedCalibration::report() const {
  constexpr double kDeg = 180.0 / M_PI;
  std::string out = "driftlab calibrate: " + std::to_string(trials) + " trials on '" + surface + "'\n";
  out += "  kR (range)  m²/m    " + format_interval(range.variance_per_unit, range.variance_per_unit_low, range.variance_per_unit_high) +
         "   mm²/m   " + format_interval(range.variance_per_unit * 1e6, range.variance_per_unit_low * 1e6, range.variance_per_unit_high * 1e6) + "\n";
  out += "  kθ (turn)   rad²/rad " + format_interval(turn.variance_per_unit, turn.variance_per_unit_low, turn.variance_per_unit_high) +
         "   deg²/deg " + format_interval(turn.variance_per_unit * kDeg, turn.variance_per_unit_low * kDeg, turn.variance_per_unit_high * kDeg) + "\n";
  out += "  kD (drift)  rad²/m  " + format_interval(drift_variance_rad2_per_m, drift_variance_low, drift_variance_high) +
         "   deg²/m  " + format_interval(drift_variance_rad2_per_m * kDeg * kDeg, drift_variance_low * kDeg * kDeg, drift_variance_high * kDeg * kDeg) + "\n";
  out += "  distance scale (true/encoder) " + format_interval(range.systematic_scale, range.systematic_scale_low, range.systematic_scale_high) + "\n";
  out += "  turn scale (true/encoder)     " + format_interval(turn.systematic_scale, turn.systematic_scale_low, turn.systematic_scale_high) + "\n";
  char drift[96];
  std::snprintf(drift, sizeof drift, "  mean heading drift %.4g rad/m (%.4g deg/m)\n", drift_mean_rad_per_m, drift_mean_rad_per_m * kDeg);
  out += drift;
  out += "paste under a gaussian or samples estimator:\n" + yaml_block();
  return out;
}

}  // namespace driftlab
