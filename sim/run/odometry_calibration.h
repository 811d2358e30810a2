// SPDX-License-Identifier: Apache-2.0
// §1.4.6's measurement, run in the simulator: repeated 1 m moves and full
// turns of the scenario's robot on one surface, each trial with a fresh seed,
// comparing what the encoders said with what the robot did. Gives the
// simulated robot's kR, kθ, kD and systematic scale factors with 95%
// confidence intervals, as a block to paste into a scenario's estimator.
#pragma once

#include <optional>
#include <string>

#include "estimators/calibration.h"
#include "estimators/odometry_error_model.h"
#include "sim/run/scenario.h"

namespace driftlab {

struct SimulatedCalibrationSettings {
  int trials = 50;
  double move_m = 1.0;
  double turn_rad = 2.0 * M_PI;
  std::optional<std::string> surface;  // default: the world's floor surface
};

struct SimulatedCalibration {
  std::string surface;
  int trials = 0;
  CalibrationResult range;  // from the moves: kR (m²/m), distance scale
  CalibrationResult turn;   // from the turns: kθ (rad²/rad), turn scale
  // Heading change during the straight moves: its variance per metre is kD.
  double drift_mean_rad_per_m = 0.0;
  double drift_variance_rad2_per_m = 0.0;
  double drift_variance_low = 0.0, drift_variance_high = 0.0;  // 95%
  OdometryErrorModel model;
  OdometryCorrection correction;

  // The report, in SI with the notes' units beside them, ending with the YAML block.
  std::string report() const;
  std::string yaml_block() const;
};

// Throws ConfigError (through the scenario's surface names) or std::runtime_error.
SimulatedCalibration calibrate_in_simulation(const Scenario& scenario, const SimulatedCalibrationSettings& settings);

}  // namespace driftlab
