// SPDX-License-Identifier: Apache-2.0
// Typed readers of the notes' model parameters, shared by every block that
// carries them (an estimator's belief, the simulated encoders' model, the
// simulated sonar, a filter's sonar model). Each reads its keys from a map the
// caller owns (and finishes), with the value already in the struct as the
// default, so every default lives in one place: the struct's initializer.
#pragma once

#include <optional>

#include "estimators/odometry_error_model.h"
#include "estimators/sonar_model.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

// distance_scale, turn_scale, drift_rad_per_m: the systematic correction (§1.4.1).
void read_odometry_correction(YamlMap& map, OdometryCorrection* correction);

// k_range_m2_per_m, k_turn_rad2_per_rad, k_drift_rad2_per_m, all required (§1.4.2).
OdometryErrorModel read_odometry_error_model(YamlMap& map);

// The echo's physics (§5.4): range_sigma_m, false_positive_rate_per_m,
// multi_reflection_rate_per_m, beta_at_zero, beta_slope_per_m.
void read_sonar_echo(YamlMap& map, SonarModelParameters* parameters);

// `{min: a, max: b}`, either or both, each within `rule`, min <= max; `what`
// names the bound in the message when both are missing ("a bound").
void read_min_max(YamlMap& map, const NumberRule& rule, const char* what, std::optional<double>* min,
                  std::optional<double>* max);

}  // namespace driftlab
