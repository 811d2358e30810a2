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

}  // namespace driftlab
