// SPDX-License-Identifier: Apache-2.0
// What every built-in estimator believes of the odometry: the systematic
// correction it applies (§1.4.1, `correction:`) and, for those that keep an
// uncertainty, the error model (§1.4.2, `error_model:`).
#pragma once

#include <optional>

#include "estimators/odometry_error_model.h"
#include "estimators/systematic_error_prior.h"
#include "sim/config/yaml_reader.h"

namespace driftlab {

struct OdometryBelief {
  OdometryCorrection correction;
  OdometryErrorModel error_model;
};

// An entry's `correction:` block (none: no correction).
OdometryCorrection read_correction_block(YamlMap& entry);
// `correction:` (optional) and `error_model:` (required), in that order.
OdometryBelief read_odometry_belief(YamlMap& entry);
// `systematic_prior:` (optional; gaussian and samples): what the correction
// may still be off by, each key 0 to 1, default 0 (systematic_error_prior.h).
std::optional<SystematicErrorPrior> read_systematic_prior_block(YamlMap& entry);

}  // namespace driftlab
