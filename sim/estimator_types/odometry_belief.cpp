// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/odometry_belief.h"

#include "sim/config/model_parameters.h"

namespace driftlab {

OdometryCorrection read_correction_block(YamlMap& entry) {
  OdometryCorrection correction;
  if (entry.has("correction")) {
    YamlMap block = entry.map("correction");
    read_odometry_correction(block, &correction);
    block.finish();
  }
  return correction;
}

OdometryBelief read_odometry_belief(YamlMap& entry) {
  OdometryBelief belief;
  belief.correction = read_correction_block(entry);
  YamlMap error_model = entry.map("error_model");
  belief.error_model = read_odometry_error_model(error_model);
  error_model.finish();
  return belief;
}

std::optional<SystematicErrorPrior> read_systematic_prior_block(YamlMap& entry) {
  if (!entry.has("systematic_prior")) return std::nullopt;
  YamlMap map = entry.map("systematic_prior");
  const NumberRule up_to_one{0.0, 1.0, false};
  SystematicErrorPrior p;
  p.distance_scale_sigma = map.number("distance_scale_sigma", 0.0, up_to_one);
  p.turn_scale_sigma = map.number("turn_scale_sigma", 0.0, up_to_one);
  p.drift_sigma_rad_per_m = map.number("drift_sigma_rad_per_m", 0.0, up_to_one);
  p.distance_scale_walk_per_m = map.number("distance_scale_walk_per_m", 0.0, up_to_one);
  p.turn_scale_walk_per_rad = map.number("turn_scale_walk_per_rad", 0.0, up_to_one);
  p.drift_walk_rad2_per_m3 = map.number("drift_walk_rad2_per_m3", 0.0, up_to_one);
  map.finish();
  return p;
}

}  // namespace driftlab
