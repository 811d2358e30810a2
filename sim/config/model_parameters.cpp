// SPDX-License-Identifier: Apache-2.0
#include "sim/config/model_parameters.h"

#include <string>

namespace driftlab {

void read_odometry_correction(YamlMap& map, OdometryCorrection* c) {
  c->distance_scale = map.number("distance_scale", c->distance_scale, kPositive);
  c->turn_scale = map.number("turn_scale", c->turn_scale, kPositive);
  c->drift_rad_per_m = map.number("drift_rad_per_m", c->drift_rad_per_m);
}

OdometryErrorModel read_odometry_error_model(YamlMap& map) {
  OdometryErrorModel m;
  m.k_range_m2_per_m = map.required_number("k_range_m2_per_m", kNonNegative);
  m.k_turn_rad2_per_rad = map.required_number("k_turn_rad2_per_rad", kNonNegative);
  m.k_drift_rad2_per_m = map.required_number("k_drift_rad2_per_m", kNonNegative);
  return m;
}

void read_sonar_echo(YamlMap& map, SonarModelParameters* p) {
  // An echo wider than the max range is no range reading (SonarModelParameters).
  p->range_sigma_m = map.number("range_sigma_m", p->range_sigma_m, {0.0, p->max_range_m, true});
  p->false_positive_rate_per_m = map.number("false_positive_rate_per_m", p->false_positive_rate_per_m, kNonNegative);
  p->multi_reflection_rate_per_m = map.number("multi_reflection_rate_per_m", p->multi_reflection_rate_per_m, kNonNegative);
  p->beta_at_zero = map.number("beta_at_zero", p->beta_at_zero, {0.0, 1.0, false});
  p->beta_slope_per_m = map.number("beta_slope_per_m", p->beta_slope_per_m);
}

void read_min_max(YamlMap& map, const NumberRule& rule, const char* what, std::optional<double>* min,
                  std::optional<double>* max) {
  if (map.has("min")) *min = map.required_number("min", rule);
  if (map.has("max")) *max = map.required_number("max", rule);
  if (!*min && !*max) map.fail("max", std::string(what) + " needs 'min', 'max' or both");
  if (*min && *max && **min > **max) map.fail("min", "must not exceed max");
}

}  // namespace driftlab
