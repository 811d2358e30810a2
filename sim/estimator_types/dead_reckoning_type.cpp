// SPDX-License-Identifier: Apache-2.0
#include "sim/estimator_types/dead_reckoning_type.h"

#include "sim/estimator_types/odometry_belief.h"

namespace driftlab {

namespace {

DeadReckoningTypeSettings read_dead_reckoning(YamlMap& entry, const EstimatorReading&) {
  DeadReckoningTypeSettings settings;
  settings.correction = read_correction_block(entry);
  settings.integration = choice(entry, "integration", settings.integration,
                                {{"straight_then_turn", OdometryIntegration::kStraightThenTurn},
                                 {"arc", OdometryIntegration::kArc}});
  return settings;
}

std::unique_ptr<PoseEstimator> make_dead_reckoning(const EstimatorContext& context,
                                                   const DeadReckoningTypeSettings& settings) {
  return std::make_unique<DeadReckoning>(context.name, context.geometry, context.X_map_base_start,
                                         settings.integration, settings.correction);
}

}  // namespace

const EstimatorType& dead_reckoning_estimator_type() {
  static const EstimatorType type = [] {
    EstimatorType t = typed_estimator_type("dead_reckoning", read_dead_reckoning, make_dead_reckoning);
    t.has_covariance = false;
    return t;
  }();
  return type;
}

}  // namespace driftlab
